#include "engine/dictionary/ksvd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include "engine/dictionary/atom_seeding.hpp"
#include "engine/dictionary/atom_update.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/dictionary/correlation.hpp"
#include "engine/dictionary/prng.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

[[noreturn]] void reject(ErrorCode code, const std::string& what) {
  throw Error(code, "K-SVD: " + what);
}

bool finite_non_negative(double v) { return v >= 0.0 && std::isfinite(v); }

void check_options(const KsvdOptions& options) {
  if (options.atoms < 1) reject(ErrorCode::InvalidArgument, "atoms must be >= 1");
  if (options.atoms > BatchOmp::kMaxAtoms) {
    reject(ErrorCode::LimitExceeded, "atoms is " + std::to_string(options.atoms) +
                                         ", the limit is " + std::to_string(BatchOmp::kMaxAtoms));
  }
  if (options.sparsity < 1) reject(ErrorCode::InvalidArgument, "sparsity must be >= 1");
  if (options.iterations < 0) reject(ErrorCode::InvalidArgument, "iterations must be >= 0");
  if (!finite_non_negative(options.target_rms)) {
    reject(ErrorCode::InvalidArgument, "target_rms must be finite and >= 0");
  }
  if (!options.grow) return;
  if (options.iterations < 1) {
    reject(ErrorCode::InvalidArgument, "grow needs iterations >= 1");
  }
  if (options.max_atoms < options.atoms) {
    reject(ErrorCode::InvalidArgument, "max_atoms " + std::to_string(options.max_atoms) +
                                           " is below atoms " + std::to_string(options.atoms));
  }
  if (options.max_atoms > BatchOmp::kMaxAtoms) {
    reject(ErrorCode::LimitExceeded, "max_atoms is " + std::to_string(options.max_atoms) +
                                         ", the limit is " + std::to_string(BatchOmp::kMaxAtoms));
  }
  if (!finite_non_negative(options.grow_target_rms)) {
    reject(ErrorCode::InvalidArgument, "grow_target_rms must be finite and >= 0");
  }
}

void check_inputs(const Eigen::MatrixXd& signals, const KsvdOptions& options,
                  const Eigen::MatrixXd* initial_atoms) {
  check_options(options);
  if (signals.rows() < 1 || signals.cols() < 1) {
    reject(ErrorCode::InvalidArgument, "no training signals (" +
                                           std::to_string(signals.rows()) + " by " +
                                           std::to_string(signals.cols()) + ")");
  }
  if (signals.cols() > std::numeric_limits<std::uint32_t>::max()) {
    reject(ErrorCode::LimitExceeded,
           std::to_string(signals.cols()) + " training signals exceed 2^32 - 1");
  }
  for (Eigen::Index i = 0; i < signals.cols(); ++i) {
    if (!signals.col(i).allFinite()) {
      reject(ErrorCode::InvalidArgument,
             "training signal " + std::to_string(i) + " has a non-finite sample");
    }
  }
  if (initial_atoms == nullptr) return;
  if (initial_atoms->rows() != signals.rows() || initial_atoms->cols() > options.atoms) {
    reject(ErrorCode::InvalidArgument,
           "initial atoms are " + std::to_string(initial_atoms->rows()) + " by " +
               std::to_string(initial_atoms->cols()) + ", need " +
               std::to_string(signals.rows()) + " rows and at most " +
               std::to_string(options.atoms) + " columns");
  }
}

double rms_of(const std::vector<double>& residual_sq, Eigen::Index samples) {
  double sum = 0.0;
  for (double r : residual_sq) sum += r;
  return std::sqrt(sum / (static_cast<double>(samples) * static_cast<double>(residual_sq.size())));
}

// Signals per piece of parallel work: a multiple of the OMP's signal block,
// so every signal is coded in the same block whatever runs the pieces.
constexpr Eigen::Index kPieceSignals = 32 * RowMajorAtoms::kSignalBlock;

// The signals in pieces of kPieceSignals columns, run by the caller's runner.
class SignalPieces {
 public:
  SignalPieces(Eigen::Index signals, const PieceRunner& run) : signals_(signals), run_(run) {}

  template <class Body>  // body(first column, column count)
  void operator()(Body&& body) const {
    const auto pieces = static_cast<std::size_t>((signals_ + kPieceSignals - 1) / kPieceSignals);
    const auto one = [&](std::size_t p) {
      const Eigen::Index first = static_cast<Eigen::Index>(p) * kPieceSignals;
      body(first, std::min(kPieceSignals, signals_ - first));
    };
    run_pieces(run_, pieces, one);
  }

  const PieceRunner& runner() const { return run_; }

 private:
  Eigen::Index signals_;
  const PieceRunner& run_;
};

// The alternation itself: the current dictionary, the codes of every
// training signal and their exact residuals.
class KsvdTrainer {
 public:
  KsvdTrainer(const Eigen::MatrixXd& signals, const OmpOptions& omp_options,
              Eigen::MatrixXd dictionary, Xoshiro256& rng, const PieceRunner& run)
      : signals_(signals), omp_options_(omp_options), rng_(rng),
        dictionary_(std::move(dictionary)), pieces_(signals.cols(), run) {}

  // One OMP pass and one atom-update sweep; returns the RMS residual.
  double iterate() {
    encode();
    update_atoms(signals_, dictionary_, codes_, pieces_.runner());
    update_residuals();
    replace_unused_atoms(signals_, residual_sq_, atom_usage(codes_, dictionary_.cols()),
                         dictionary_, rng_);
    return rms();
  }

  void grow(Eigen::Index count) {
    add_atoms_from_residuals(signals_, codes_, residual_sq_, count, dictionary_, rng_);
  }

  // Codes for a dictionary that was never iterated.
  void ensure_codes() {
    if (has_codes_) return;
    encode();
    update_residuals();
  }

  double rms() const { return rms_of(residual_sq_, signals_.rows()); }
  Eigen::Index atom_count() const { return dictionary_.cols(); }
  Eigen::MatrixXd& dictionary() { return dictionary_; }
  std::vector<SparseCode>& codes() { return codes_; }

 private:
  void update_residuals() {
    residual_sq_.resize(codes_.size());
    pieces_([&](Eigen::Index first, Eigen::Index count) {
      const std::vector<double> r = residual_norms_sq(
          signals_.middleCols(first, count), dictionary_,
          std::span<const SparseCode>(codes_).subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(count)));
      std::copy(r.begin(), r.end(), residual_sq_.begin() + first);
    });
  }

  void encode() {
    const BatchOmp omp(dictionary_);
    const auto n = static_cast<std::size_t>(signals_.cols());
    fresh_.resize(n);
    fresh_residual_sq_.resize(n);
    pieces_([&](Eigen::Index first, Eigen::Index count) {
      std::vector<SparseCode> codes;
      std::vector<double> residual_sq;
      OmpWorkspace workspace;
      omp.encode_columns(signals_.middleCols(first, count), omp_options_, codes, residual_sq, workspace);
      std::move(codes.begin(), codes.end(), fresh_.begin() + first);
      std::copy(residual_sq.begin(), residual_sq.end(), fresh_residual_sq_.begin() + first);
    });
    if (!has_codes_) {
      codes_.swap(fresh_);
      has_codes_ = true;
      return;
    }
    // Keep a previous code that still fits better and already meets the
    // sparsity limit; this is what makes the RMS history monotone.
    for (std::size_t i = 0; i < codes_.size(); ++i) {
      const double fresh = fresh_residual_sq_[i];
      if (fresh > residual_sq_[i] && fresh > omp_options_.target_residual_sq) continue;
      std::swap(codes_[i], fresh_[i]);
    }
  }

  const Eigen::MatrixXd& signals_;
  OmpOptions omp_options_;
  Xoshiro256& rng_;
  Eigen::MatrixXd dictionary_;
  std::vector<SparseCode> codes_;
  std::vector<double> residual_sq_;
  std::vector<SparseCode> fresh_;
  std::vector<double> fresh_residual_sq_;
  SignalPieces pieces_;
  bool has_codes_ = false;
};

}  // namespace

KsvdResult learn_dictionary(const Eigen::MatrixXd& signals, const KsvdOptions& options,
                            const Eigen::MatrixXd* initial_atoms, const PieceRunner& run) {
  check_inputs(signals, options, initial_atoms);
  Xoshiro256 rng(options.seed);
  const double samples = static_cast<double>(signals.rows());
  const OmpOptions omp_options{options.sparsity,
                               samples * options.target_rms * options.target_rms};
  KsvdTrainer trainer(signals, omp_options,
                      seed_dictionary(signals, initial_atoms, options.atoms, rng), rng, run);
  KsvdResult result;
  for (;;) {
    for (int it = 0; it < options.iterations; ++it) {
      result.atom_history.push_back(static_cast<int>(trainer.atom_count()));
      result.rms_history.push_back(trainer.iterate());
    }
    const Eigen::Index atoms = trainer.atom_count();
    if (!options.grow || trainer.rms() <= options.grow_target_rms ||
        atoms >= options.max_atoms) {
      break;
    }
    trainer.grow(std::min<Eigen::Index>((atoms + 3) / 4, options.max_atoms - atoms));
  }
  trainer.ensure_codes();
  result.rms = trainer.rms();
  result.dictionary = std::move(trainer.dictionary());
  result.codes = std::move(trainer.codes());
  return result;
}

}  // namespace sspc::engine
