#include "engine/dictionary/atom_seeding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "engine/dictionary/kernels.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

constexpr int kRandomAttempts = 64;

const double* column_of(const Eigen::Ref<const Eigen::MatrixXd>& m, std::size_t i) {
  return m.data() + static_cast<Eigen::Index>(i) * m.outerStride();
}

}  // namespace

AtomSlots::AtomSlots(Eigen::MatrixXd& dictionary, std::vector<unsigned char> live)
    : dictionary_(dictionary),
      live_(std::move(live)),
      unit_(static_cast<std::size_t>(dictionary.rows())) {}

bool AtomSlots::try_place(Eigen::Index column, const double* candidate) {
  const auto k = static_cast<std::size_t>(dictionary_.rows());
  const double norm_sq = kernels::dot(candidate, candidate, k);
  if (!(norm_sq >= std::numeric_limits<double>::min()) || !std::isfinite(norm_sq)) {
    return false;
  }
  const double norm = std::sqrt(norm_sq);
  for (std::size_t i = 0; i < k; ++i) unit_[i] = candidate[i] / norm;
  for (Eigen::Index j = 0; j < dictionary_.cols(); ++j) {
    if (!live_[static_cast<std::size_t>(j)] || j == column) continue;
    const double cosine = kernels::dot(unit_.data(), dictionary_.col(j).data(), k);
    if (std::abs(cosine) > kParallelCosine) return false;
  }
  std::copy(unit_.begin(), unit_.end(), dictionary_.col(column).data());
  live_[static_cast<std::size_t>(column)] = 1;
  return true;
}

void AtomSlots::place_random(Eigen::Index column, Xoshiro256& rng) {
  std::vector<double> candidate(static_cast<std::size_t>(dictionary_.rows()));
  for (int attempt = 0; attempt < kRandomAttempts; ++attempt) {
    for (double& v : candidate) v = rng.symmetric();
    if (try_place(column, candidate.data())) return;
  }
  // Only reachable when the space has no new direction left (k = 1).
  const double norm = std::sqrt(kernels::dot(candidate.data(), candidate.data(), candidate.size()));
  for (std::size_t i = 0; i < candidate.size(); ++i) {
    dictionary_(static_cast<Eigen::Index>(i), column) = norm > 0.0 ? candidate[i] / norm : 1.0;
  }
  live_[static_cast<std::size_t>(column)] = 1;
}

std::vector<std::uint32_t> worst_first(const std::vector<double>& residual_sq) {
  std::vector<std::uint32_t> order(residual_sq.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (residual_sq[a] != residual_sq[b]) return residual_sq[a] > residual_sq[b];
    return a < b;
  });
  return order;
}

Eigen::MatrixXd seed_dictionary(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                const Eigen::MatrixXd* initial_atoms, Eigen::Index atoms,
                                Xoshiro256& rng) {
  Eigen::MatrixXd dictionary = Eigen::MatrixXd::Zero(signals.rows(), atoms);
  AtomSlots slots(dictionary, std::vector<unsigned char>(static_cast<std::size_t>(atoms), 0));
  Eigen::Index filled = 0;
  if (initial_atoms != nullptr) {
    for (; filled < initial_atoms->cols(); ++filled) {
      if (!initial_atoms->col(filled).allFinite() ||
          !slots.try_place(filled, initial_atoms->col(filled).data())) {
        throw Error(ErrorCode::InvalidArgument,
                    "K-SVD: initial atom " + std::to_string(filled) +
                        " is zero, not finite, or parallel to an earlier one");
      }
    }
  }
  // Partial Fisher-Yates: candidates are drawn without replacement.
  std::vector<std::uint32_t> order(static_cast<std::size_t>(signals.cols()));
  std::iota(order.begin(), order.end(), 0u);
  for (std::size_t t = 0; t < order.size() && filled < atoms; ++t) {
    const std::size_t pick = t + static_cast<std::size_t>(rng.below(order.size() - t));
    std::swap(order[t], order[pick]);
    if (slots.try_place(filled, column_of(signals, order[t]))) ++filled;
  }
  for (; filled < atoms; ++filled) slots.place_random(filled, rng);
  return dictionary;
}

std::size_t replace_unused_atoms(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                 const std::vector<double>& residual_sq,
                                 const std::vector<std::uint32_t>& usage,
                                 Eigen::MatrixXd& dictionary, Xoshiro256& rng) {
  std::vector<unsigned char> live(usage.size());
  std::size_t unused = 0;
  for (std::size_t j = 0; j < usage.size(); ++j) {
    live[j] = usage[j] > 0;
    unused += usage[j] == 0;
  }
  if (unused == 0) return 0;
  AtomSlots slots(dictionary, std::move(live));
  const std::vector<std::uint32_t> order = worst_first(residual_sq);
  std::size_t next = 0;
  for (std::size_t j = 0; j < usage.size(); ++j) {
    if (usage[j] > 0) continue;
    const auto column = static_cast<Eigen::Index>(j);
    bool placed = false;
    while (!placed && next < order.size()) {
      placed = slots.try_place(column, column_of(signals, order[next++]));
    }
    if (!placed) slots.place_random(column, rng);
  }
  return unused;
}

void add_atoms_from_residuals(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                              const std::vector<SparseCode>& codes,
                              const std::vector<double>& residual_sq, Eigen::Index count,
                              Eigen::MatrixXd& dictionary, Xoshiro256& rng) {
  const Eigen::Index old_count = dictionary.cols();
  const auto k = static_cast<std::size_t>(dictionary.rows());
  dictionary.conservativeResize(Eigen::NoChange, old_count + count);
  dictionary.rightCols(count).setZero();
  std::vector<unsigned char> live(static_cast<std::size_t>(old_count + count), 0);
  std::fill_n(live.begin(), old_count, 1);
  AtomSlots slots(dictionary, std::move(live));
  const std::vector<std::uint32_t> order = worst_first(residual_sq);
  std::vector<double> r(k);
  Eigen::Index column = old_count;
  for (std::size_t next = 0; next < order.size() && column < old_count + count; ++next) {
    const SparseCode& code = codes[order[next]];
    std::copy_n(column_of(signals, order[next]), k, r.begin());
    for (std::size_t t = 0; t < code.atoms.size(); ++t) {
      kernels::axpy(-code.values[t], dictionary.col(code.atoms[t]).data(), r.data(), k);
    }
    if (slots.try_place(column, r.data())) ++column;
  }
  for (; column < old_count + count; ++column) slots.place_random(column, rng);
}

}  // namespace sspc::engine
