#include "engine/dictionary/atom_update.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/dictionary/kernels.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

// For each atom, the (signal, position in its code) pairs that use it.
struct AtomUsers {
  std::vector<std::size_t> offsets;  // d + 1
  std::vector<std::uint32_t> signal;
  std::vector<std::uint16_t> slot;
};

void check_codes(const std::vector<SparseCode>& codes, Eigen::Index atom_count,
                 Eigen::Index signal_count) {
  if (static_cast<Eigen::Index>(codes.size()) != signal_count) {
    throw Error(ErrorCode::InvalidArgument,
                "K-SVD atom update: " + std::to_string(codes.size()) + " codes for " +
                    std::to_string(signal_count) + " signals");
  }
  std::vector<unsigned char> seen(static_cast<std::size_t>(atom_count), 0);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    validate_code(codes[i], atom_count);
    for (std::uint16_t atom : codes[i].atoms) {
      if (seen[atom]) {
        throw Error(ErrorCode::InvalidArgument, "K-SVD atom update: code " +
                                                    std::to_string(i) + " uses atom " +
                                                    std::to_string(atom) + " twice");
      }
      seen[atom] = 1;
    }
    for (std::uint16_t atom : codes[i].atoms) seen[atom] = 0;
  }
}

AtomUsers index_users(const std::vector<SparseCode>& codes, std::size_t atom_count) {
  AtomUsers users;
  users.offsets.assign(atom_count + 1, 0);
  for (const SparseCode& code : codes) {
    for (std::uint16_t atom : code.atoms) ++users.offsets[atom + 1];
  }
  for (std::size_t j = 0; j < atom_count; ++j) users.offsets[j + 1] += users.offsets[j];
  users.signal.resize(users.offsets[atom_count]);
  users.slot.resize(users.offsets[atom_count]);
  std::vector<std::size_t> next(users.offsets.begin(), users.offsets.end() - 1);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const SparseCode& code = codes[i];
    for (std::size_t t = 0; t < code.atoms.size(); ++t) {
      const std::size_t at = next[code.atoms[t]]++;
      users.signal[at] = static_cast<std::uint32_t>(i);
      users.slot[at] = static_cast<std::uint16_t>(t);
    }
  }
  return users;
}

// Users per piece of one atom's update. Fixed, so each piece's partial
// sums, added in piece order, give the same atom however the pieces run.
constexpr std::size_t kUserPiece = 512;

// One piece's share of E g: Y_I g, and X_I g over the atoms it met.
struct PartialDirection {
  std::vector<double> signal_sum;      // k
  std::vector<double> weights;         // d
  std::vector<std::uint16_t> touched;  // atoms with a weight, in order of sight
};

class AtomUpdater {
 public:
  AtomUpdater(const Eigen::Ref<const Eigen::MatrixXd>& signals, Eigen::MatrixXd& dictionary,
              std::vector<SparseCode>& codes, const PieceRunner& run)
      : signals_(signals),
        dictionary_(dictionary),
        codes_(codes),
        run_(run),
        users_(index_users(codes, static_cast<std::size_t>(dictionary.cols()))),
        k_(static_cast<std::size_t>(dictionary.rows())),
        d_(static_cast<std::size_t>(dictionary.cols())),
        direction_(k_),
        weights_(d_, 0.0),
        projections_(d_, 0.0),
        touched_flag_(d_, 0) {}

  void update(std::size_t atom) {
    const std::size_t begin = users_.offsets[atom];
    const std::size_t end = users_.offsets[atom + 1];
    if (begin == end) return;
    const ItemPieces pieces{end - begin, kUserPiece};
    if (!gather_direction(begin, pieces)) {
      // E g vanished: keep the atom, still refit its coefficients.
      std::copy_n(dictionary_.col(static_cast<Eigen::Index>(atom)).data(), k_,
                  direction_.begin());
    }
    for (std::uint16_t j : touched_) {
      projections_[j] = kernels::dot(dictionary_.col(j).data(), direction_.data(), k_);
    }
    run_pieces(run_, pieces.count(), [&](std::size_t p) {
      refit_coefficients(begin + pieces.begin(p), begin + pieces.end(p));
    });
    std::copy(direction_.begin(), direction_.end(),
              dictionary_.col(static_cast<Eigen::Index>(atom)).data());
    for (std::uint16_t j : touched_) {
      touched_flag_[j] = 0;
      weights_[j] = 0.0;
    }
    touched_.clear();
  }

 private:
  const double* signal(std::uint32_t i) const {
    return signals_.data() + static_cast<Eigen::Index>(i) * signals_.outerStride();
  }

  // The users [begin, end)'s sums, from zero.
  PartialDirection gather_piece(std::size_t begin, std::size_t end) const {
    PartialDirection part{std::vector<double>(k_, 0.0), std::vector<double>(d_, 0.0), {}};
    std::vector<unsigned char> seen(d_, 0);
    for (std::size_t u = begin; u < end; ++u) {
      const SparseCode& code = codes_[users_.signal[u]];
      const std::uint16_t slot = users_.slot[u];
      const double g = code.values[slot];
      kernels::axpy(g, signal(users_.signal[u]), part.signal_sum.data(), k_);
      for (std::size_t q = 0; q < code.atoms.size(); ++q) {
        if (q == slot) continue;
        const std::uint16_t other = code.atoms[q];
        if (!seen[other]) {
          seen[other] = 1;
          part.touched.push_back(other);
        }
        part.weights[other] += g * code.values[q];
      }
    }
    return part;
  }

  // direction_ = E g normalised; false when E g is zero.
  bool gather_direction(std::size_t begin, const ItemPieces& pieces) {
    std::vector<PartialDirection> parts(pieces.count());
    run_pieces(run_, pieces.count(), [&](std::size_t p) {
      parts[p] = gather_piece(begin + pieces.begin(p), begin + pieces.end(p));
    });
    std::fill(direction_.begin(), direction_.end(), 0.0);
    for (const PartialDirection& part : parts) {
      for (std::size_t r = 0; r < k_; ++r) direction_[r] += part.signal_sum[r];
      for (std::uint16_t j : part.touched) {
        if (!touched_flag_[j]) {
          touched_flag_[j] = 1;
          touched_.push_back(j);
        }
        weights_[j] += part.weights[j];
      }
    }
    // A fixed (ascending) order for the D (X_I g) subtraction.
    std::sort(touched_.begin(), touched_.end());
    for (std::uint16_t j : touched_) {
      kernels::axpy(-weights_[j], dictionary_.col(j).data(), direction_.data(), k_);
    }
    const double norm = std::sqrt(kernels::dot(direction_.data(), direction_.data(), k_));
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    for (double& v : direction_) v /= norm;
    return true;
  }

  // g = E^T d for the new direction d, with the other atoms still in D.
  void refit_coefficients(std::size_t begin, std::size_t end) {
    for (std::size_t u = begin; u < end; ++u) {
      SparseCode& code = codes_[users_.signal[u]];
      const std::uint16_t slot = users_.slot[u];
      double g = kernels::dot(signal(users_.signal[u]), direction_.data(), k_);
      for (std::size_t q = 0; q < code.atoms.size(); ++q) {
        if (q != slot) g -= code.values[q] * projections_[code.atoms[q]];
      }
      code.values[slot] = g;
    }
  }

  const Eigen::Ref<const Eigen::MatrixXd>& signals_;
  Eigen::MatrixXd& dictionary_;
  std::vector<SparseCode>& codes_;
  const PieceRunner& run_;
  AtomUsers users_;
  std::size_t k_;
  std::size_t d_;
  std::vector<double> direction_;        // k
  std::vector<double> weights_;          // d: X_I g, other atoms only
  std::vector<double> projections_;      // d: D^T d for touched atoms
  std::vector<unsigned char> touched_flag_;
  std::vector<std::uint16_t> touched_;   // atoms sharing a code with the current one
};

}  // namespace

void update_atoms(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                  Eigen::MatrixXd& dictionary, std::vector<SparseCode>& codes, const PieceRunner& run) {
  if (signals.rows() != dictionary.rows()) {
    throw Error(ErrorCode::InvalidArgument,
                "K-SVD atom update: signals have " + std::to_string(signals.rows()) +
                    " samples, atoms have " + std::to_string(dictionary.rows()));
  }
  if (signals.cols() > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::LimitExceeded, "K-SVD atom update: " +
                                              std::to_string(signals.cols()) +
                                              " signals exceed 2^32 - 1");
  }
  check_codes(codes, dictionary.cols(), signals.cols());
  AtomUpdater updater(signals, dictionary, codes, run);
  for (std::size_t j = 0; j < static_cast<std::size_t>(dictionary.cols()); ++j) {
    updater.update(j);
  }
}

std::vector<std::uint32_t> atom_usage(const std::vector<SparseCode>& codes,
                                      Eigen::Index atom_count) {
  std::vector<std::uint32_t> usage(static_cast<std::size_t>(atom_count), 0);
  for (const SparseCode& code : codes) {
    validate_code(code, atom_count);
    for (std::uint16_t atom : code.atoms) ++usage[atom];
  }
  return usage;
}

std::vector<double> residual_norms_sq(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                      const Eigen::MatrixXd& dictionary,
                                      std::span<const SparseCode> codes) {
  if (signals.rows() != dictionary.rows() ||
      static_cast<Eigen::Index>(codes.size()) != signals.cols()) {
    throw Error(ErrorCode::InvalidArgument,
                "residual norms: " + std::to_string(signals.cols()) + " signals of " +
                    std::to_string(signals.rows()) + " samples, " +
                    std::to_string(codes.size()) + " codes, atoms of " +
                    std::to_string(dictionary.rows()) + " samples");
  }
  const auto k = static_cast<std::size_t>(signals.rows());
  std::vector<double> out(codes.size());
  std::vector<double> r(k);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const SparseCode& code = codes[i];
    validate_code(code, dictionary.cols());
    const double* y = signals.data() + static_cast<Eigen::Index>(i) * signals.outerStride();
    std::copy_n(y, k, r.begin());
    for (std::size_t t = 0; t < code.atoms.size(); ++t) {
      kernels::axpy(-code.values[t], dictionary.col(code.atoms[t]).data(), r.data(), k);
    }
    out[i] = kernels::dot(r.data(), r.data(), k);
  }
  return out;
}

}  // namespace sspc::engine
