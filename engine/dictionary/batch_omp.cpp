#include "engine/dictionary/batch_omp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/dictionary/kernels.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

// Below this fraction of ||y||^2 a correlation is rounding noise: adding its
// atom would only fit roundoff.
constexpr double kNegligibleGain = 1e-24;
// A pivot below this fraction of G_jj means atom j lies (numerically) in the
// span of the support; the Cholesky update would be singular.
constexpr double kSingularPivot = 1e-10;

std::string omp_context() { return "batch OMP: "; }

void check_dictionary(const Eigen::MatrixXd& dictionary) {
  if (dictionary.rows() == 0 || dictionary.cols() == 0) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "dictionary is empty (" + std::to_string(dictionary.rows()) +
                    " by " + std::to_string(dictionary.cols()) + ")");
  }
  if (dictionary.cols() > BatchOmp::kMaxAtoms) {
    throw Error(ErrorCode::LimitExceeded,
                omp_context() + "dictionary has " + std::to_string(dictionary.cols()) +
                    " atoms, the limit is " + std::to_string(BatchOmp::kMaxAtoms));
  }
  for (Eigen::Index j = 0; j < dictionary.cols(); ++j) {
    for (Eigen::Index i = 0; i < dictionary.rows(); ++i) {
      if (!std::isfinite(dictionary(i, j))) {
        throw Error(ErrorCode::InvalidArgument,
                    omp_context() + "dictionary entry (" + std::to_string(i) + ", " +
                        std::to_string(j) + ") is not finite");
      }
    }
  }
}

Eigen::MatrixXd gram_of(const Eigen::MatrixXd& dictionary) {
  const auto k = static_cast<std::size_t>(dictionary.rows());
  const Eigen::Index d = dictionary.cols();
  Eigen::MatrixXd gram(d, d);
  for (Eigen::Index a = 0; a < d; ++a) {
    for (Eigen::Index b = a; b < d; ++b) {
      // One dot for both halves keeps G exactly symmetric.
      const double value = kernels::dot(dictionary.col(a).data(), dictionary.col(b).data(), k);
      gram(a, b) = value;
      gram(b, a) = value;
    }
  }
  return gram;
}

}  // namespace

void OmpWorkspace::prepare(std::size_t atom_count, std::size_t padded_atoms,
                           std::size_t max_support) {
  if (correlations_.size() < RowMajorAtoms::kSignalBlock * padded_atoms) {
    correlations_.resize(RowMajorAtoms::kSignalBlock * padded_atoms);
  }
  if (alpha_.size() < atom_count) alpha_.resize(atom_count);
  if (weights_.size() < atom_count) weights_.resize(atom_count);
  if (selected_.size() < atom_count) selected_.resize(atom_count, 0);
  if (support_.size() < max_support) {
    support_.resize(max_support);
    z_.resize(max_support);
    x_.resize(max_support);
  }
  if (stride_ < max_support) {
    stride_ = max_support;
    cholesky_.assign(max_support * max_support, 0.0);
  }
}

BatchOmp::BatchOmp(Eigen::MatrixXd dictionary) : dictionary_(std::move(dictionary)) {
  check_dictionary(dictionary_);
  gram_ = gram_of(dictionary_);
  inverse_norm_sq_.resize(static_cast<std::size_t>(atom_count()));
  for (Eigen::Index j = 0; j < atom_count(); ++j) {
    const double norm_sq = gram_(j, j);
    inverse_norm_sq_[static_cast<std::size_t>(j)] = norm_sq > 0.0 ? 1.0 / norm_sq : 0.0;
  }
  rows_ = RowMajorAtoms(dictionary_);
}

void BatchOmp::check_options(const OmpOptions& options) const {
  if (options.max_atoms < 0) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "max_atoms is " + std::to_string(options.max_atoms) +
                    ", must be >= 0");
  }
  if (!(options.target_residual_sq >= 0.0) || !std::isfinite(options.target_residual_sq)) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "target_residual_sq must be finite and >= 0");
  }
}

std::size_t BatchOmp::support_limit(const OmpOptions& options) const {
  // More than k atoms are always linearly dependent, more than d repeat one.
  return static_cast<std::size_t>(
      std::min<Eigen::Index>({options.max_atoms, atom_count(), signal_size()}));
}

double BatchOmp::signal_norm_sq(const double* y, Eigen::Index column) const {
  const double norm_sq = kernels::dot(y, y, static_cast<std::size_t>(signal_size()));
  if (!std::isfinite(norm_sq)) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "signal " + std::to_string(column) +
                    " has a non-finite sample or norm");
  }
  return norm_sq;
}

double BatchOmp::encode(const Eigen::Ref<const Eigen::VectorXd>& y, const OmpOptions& options,
                        SparseCode& out, OmpWorkspace& workspace) const {
  check_options(options);
  if (y.size() != signal_size()) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "signal has " + std::to_string(y.size()) +
                    " samples, atoms have " + std::to_string(signal_size()));
  }
  const double y_norm_sq = signal_norm_sq(y.data(), 0);
  workspace.prepare(static_cast<std::size_t>(atom_count()), rows_.padded_atoms(),
                    support_limit(options));
  rows_.correlate(y.data(), workspace.correlations_.data());
  return pursue(workspace.correlations_.data(), y_norm_sq, options, out, workspace);
}

double BatchOmp::encode(const Eigen::Ref<const Eigen::VectorXd>& y, const OmpOptions& options,
                        SparseCode& out) const {
  OmpWorkspace workspace;
  return encode(y, options, out, workspace);
}

void BatchOmp::encode_columns(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                              const OmpOptions& options, std::vector<SparseCode>& codes,
                              std::vector<double>& residual_sq,
                              OmpWorkspace& workspace) const {
  check_options(options);
  if (signals.rows() != signal_size()) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "signals have " + std::to_string(signals.rows()) +
                    " samples, atoms have " + std::to_string(signal_size()));
  }
  const auto n = static_cast<std::size_t>(signals.cols());
  codes.resize(n);
  residual_sq.resize(n);
  const std::size_t padded = rows_.padded_atoms();
  workspace.prepare(static_cast<std::size_t>(atom_count()), padded, support_limit(options));
  constexpr std::size_t kBlock = RowMajorAtoms::kSignalBlock;
  const auto column = [&](std::size_t i) { return signals.data() + i * signals.outerStride(); };
  double norms[kBlock];
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    const double* ys[kBlock];
    double* alphas[kBlock];
    for (std::size_t s = 0; s < kBlock; ++s) {
      ys[s] = column(i + s);
      alphas[s] = workspace.correlations_.data() + s * padded;
      norms[s] = signal_norm_sq(ys[s], static_cast<Eigen::Index>(i + s));
    }
    rows_.correlate_block(ys, alphas);
    for (std::size_t s = 0; s < kBlock; ++s) {
      residual_sq[i + s] = pursue(alphas[s], norms[s], options, codes[i + s], workspace);
    }
  }
  for (; i < n; ++i) {
    const double norm_sq = signal_norm_sq(column(i), static_cast<Eigen::Index>(i));
    rows_.correlate(column(i), workspace.correlations_.data());
    residual_sq[i] = pursue(workspace.correlations_.data(), norm_sq, options, codes[i], workspace);
  }
}

double BatchOmp::pursue(const double* alpha0, double y_norm_sq, const OmpOptions& options,
                        SparseCode& out, OmpWorkspace& workspace) const {
  const std::size_t limit = support_limit(options);
  // Correlations of the current residual with every atom: alpha0 until the
  // first update writes alpha0 - G_I x into the workspace.
  const double* alpha = alpha0;
  // 1 / ||d_j||^2, zeroed once atom j is in the support so it is never
  // selected twice.
  double* weights = workspace.weights_.data();
  std::copy(inverse_norm_sq_.begin(), inverse_norm_sq_.end(), weights);
  const double negligible_gain = kNegligibleGain * y_norm_sq;
  double residual = y_norm_sq;
  std::size_t size = 0;
  while (size < limit && residual > options.target_residual_sq) {
    const int atom = best_atom(alpha, weights, negligible_gain);
    if (atom < 0) break;
    const auto chosen = static_cast<std::uint16_t>(atom);
    if (!extend_cholesky(chosen, size, workspace)) break;
    weights[chosen] = 0.0;
    workspace.support_[size] = chosen;
    // Forward substitution gains one entry per step; the LS residual drops by
    // exactly its square.
    const double* row = workspace.cholesky_.data() + size * workspace.stride_;
    double z = alpha0[chosen];
    for (std::size_t u = 0; u < size; ++u) z -= row[u] * workspace.z_[u];
    z /= row[size];
    workspace.z_[size] = z;
    residual -= z * z;
    ++size;
    solve_coefficients(size, workspace);
    if (size < limit && residual > options.target_residual_sq) {
      update_correlations(alpha0, size, workspace);
      alpha = workspace.alpha_.data();
    }
  }
  out.atoms.assign(workspace.support_.begin(), workspace.support_.begin() + size);
  out.values.assign(workspace.x_.begin(), workspace.x_.begin() + size);
  return std::max(residual, 0.0);
}

int BatchOmp::best_atom(const double* alpha, const double* weights, double negligible_gain) const {
  int best = -1;
  double best_gain = negligible_gain;
  const auto d = static_cast<int>(atom_count());
  for (int j = 0; j < d; ++j) {
    const double gain = alpha[j] * alpha[j] * weights[j];
    if (gain > best_gain) {
      best_gain = gain;
      best = j;
    }
  }
  return best;
}

bool BatchOmp::extend_cholesky(std::uint16_t atom, std::size_t size,
                               OmpWorkspace& workspace) const {
  const std::size_t stride = workspace.stride_;
  double* row = workspace.cholesky_.data() + size * stride;
  double pivot = gram_(atom, atom);
  for (std::size_t t = 0; t < size; ++t) {
    const double* lt = workspace.cholesky_.data() + t * stride;
    double w = gram_(workspace.support_[t], atom);
    for (std::size_t u = 0; u < t; ++u) w -= lt[u] * row[u];
    w /= lt[t];
    row[t] = w;
    pivot -= w * w;
  }
  if (!(pivot > kSingularPivot * gram_(atom, atom))) return false;
  row[size] = std::sqrt(pivot);
  return true;
}

void BatchOmp::solve_coefficients(std::size_t size, OmpWorkspace& workspace) const {
  const std::size_t stride = workspace.stride_;
  const double* chol = workspace.cholesky_.data();
  for (std::size_t t = size; t-- > 0;) {
    double x = workspace.z_[t];
    for (std::size_t u = t + 1; u < size; ++u) x -= chol[u * stride + t] * workspace.x_[u];
    workspace.x_[t] = x / chol[t * stride + t];
  }
}

void BatchOmp::update_correlations(const double* alpha0, std::size_t size,
                                   OmpWorkspace& workspace) const {
  const auto d = static_cast<std::size_t>(atom_count());
  double* alpha = workspace.alpha_.data();
  // alpha = alpha0 - x_0 g_0 first, then the other terms in support order.
  const double x0 = workspace.x_[0];
  const double* g0 = gram_.col(workspace.support_[0]).data();
  for (std::size_t j = 0; j < d; ++j) alpha[j] = alpha0[j] - x0 * g0[j];
  for (std::size_t t = 1; t < size; ++t) {
    kernels::axpy(-workspace.x_[t], gram_.col(workspace.support_[t]).data(), alpha, d);
  }
}

double BatchOmp::encode_with_support(const Eigen::Ref<const Eigen::VectorXd>& y,
                                     std::span<const std::uint16_t> atoms, SparseCode& out,
                                     OmpWorkspace& workspace) const {
  if (y.size() != signal_size()) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "signal has " + std::to_string(y.size()) +
                    " samples, atoms have " + std::to_string(signal_size()));
  }
  if (atoms.size() > static_cast<std::size_t>(std::min(atom_count(), signal_size()))) {
    throw Error(ErrorCode::InvalidArgument,
                omp_context() + "support of " + std::to_string(atoms.size()) +
                    " atoms cannot be independent in a " + std::to_string(signal_size()) +
                    " by " + std::to_string(atom_count()) + " dictionary");
  }
  const double y_norm_sq = signal_norm_sq(y.data(), 0);
  workspace.prepare(static_cast<std::size_t>(atom_count()), rows_.padded_atoms(), atoms.size());
  const auto k = static_cast<std::size_t>(signal_size());
  double residual = y_norm_sq;
  std::size_t size = 0;
  const auto fail = [&](const std::string& what) {
    for (std::size_t t = 0; t < size; ++t) workspace.selected_[workspace.support_[t]] = 0;
    throw Error(ErrorCode::InvalidArgument, omp_context() + "support entry " +
                                                std::to_string(size) + " (atom " +
                                                std::to_string(atoms[size]) + ") " + what);
  };
  for (; size < atoms.size(); ++size) {
    const std::uint16_t atom = atoms[size];
    if (atom >= atom_count()) fail("is out of range");
    if (workspace.selected_[atom]) fail("repeats an earlier atom");
    if (!extend_cholesky(atom, size, workspace)) fail("is linearly dependent on the others");
    workspace.selected_[atom] = 1;
    workspace.support_[size] = atom;
    const double* row = workspace.cholesky_.data() + size * workspace.stride_;
    double z = kernels::sequential_dot(dictionary_.col(atom).data(), y.data(), k);
    for (std::size_t u = 0; u < size; ++u) z -= row[u] * workspace.z_[u];
    z /= row[size];
    workspace.z_[size] = z;
    residual -= z * z;
  }
  solve_coefficients(size, workspace);
  // From the workspace copy: `atoms` may view out.atoms itself (refit in place).
  out.atoms.assign(workspace.support_.begin(), workspace.support_.begin() + size);
  out.values.assign(workspace.x_.begin(), workspace.x_.begin() + size);
  for (std::uint16_t atom : out.atoms) workspace.selected_[atom] = 0;
  return std::max(residual, 0.0);
}

double BatchOmp::encode_with_support(const Eigen::Ref<const Eigen::VectorXd>& y,
                                     std::span<const std::uint16_t> atoms,
                                     SparseCode& out) const {
  OmpWorkspace workspace;
  return encode_with_support(y, atoms, out, workspace);
}

}  // namespace sspc::engine
