#pragma once
// Batch orthogonal matching pursuit (Rubinstein, Zibulevsky and Elad, 2008,
// "Efficient implementation of the K-SVD algorithm using batch orthogonal
// matching pursuit"). With the Gram matrix G = D^T D precomputed, a signal
// costs one correlation alpha0 = D^T y (k*d multiply-adds) and then only
// d-sized updates: the support grows by the atom of largest normalised
// correlation, the least-squares solution on the support comes from a
// progressive Cholesky factor of G restricted to it, and the residual norm
// is tracked as ||y||^2 - ||L^-1 alpha0_I||^2 without ever forming y - D x.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/dictionary/correlation.hpp"
#include "engine/dictionary/sparse_code.hpp"

namespace sspc::engine {

struct OmpOptions {
  int max_atoms = 8;                // T: at most this many atoms per signal
  double target_residual_sq = 0.0;  // stop once ||y - D x||^2 <= this; 0: T only
};

// Scratch buffers for one thread. Reusing one across calls avoids every
// allocation on the hot path; never share one between concurrent calls.
class OmpWorkspace {
 public:
  OmpWorkspace() = default;

 private:
  friend class BatchOmp;
  void prepare(std::size_t atom_count, std::size_t padded_atoms, std::size_t max_support);

  std::vector<double> correlations_;     // RowMajorAtoms::kSignalBlock by padded atoms
  std::vector<double> alpha_;            // d: alpha0 - G_I x
  std::vector<double> weights_;          // d: selection weights of one pursuit
  std::vector<unsigned char> selected_;  // d flags, all zero between calls
  std::vector<std::uint16_t> support_;   // T
  std::vector<double> cholesky_;         // T by T, row-major lower triangle L
  std::vector<double> z_;                // T: L^-1 alpha0_I
  std::vector<double> x_;                // T: coefficients on the support
  std::size_t stride_ = 0;               // row stride of cholesky_
};

// Immutable once built: const methods may run concurrently, each thread with
// its own OmpWorkspace.
class BatchOmp {
 public:
  // Largest dictionary accepted: G alone is d by d doubles (128 MiB here).
  static constexpr Eigen::Index kMaxAtoms = 4096;

  // dictionary: k by d, finite, normally unit-norm columns (other norms are
  // handled: selection uses |d_j^T r| / ||d_j||; zero columns are never
  // selected). Throws InvalidArgument for an empty or non-finite dictionary,
  // LimitExceeded for d > kMaxAtoms.
  explicit BatchOmp(Eigen::MatrixXd dictionary);

  Eigen::Index signal_size() const { return dictionary_.rows(); }  // k
  Eigen::Index atom_count() const { return dictionary_.cols(); }   // d
  const Eigen::MatrixXd& dictionary() const { return dictionary_; }  // k by d
  const Eigen::MatrixXd& gram() const { return gram_; }              // d by d

  // Sparse code of y (k samples): stops after options.max_atoms atoms, once
  // the squared residual is <= options.target_residual_sq, when no unused
  // atom correlates with the residual, or when the next atom is
  // (numerically) in the span of the support. out.atoms lists atoms in
  // selection order. Returns ||y - D x||^2.
  double encode(const Eigen::Ref<const Eigen::VectorXd>& y, const OmpOptions& options,
                SparseCode& out, OmpWorkspace& workspace) const;
  double encode(const Eigen::Ref<const Eigen::VectorXd>& y, const OmpOptions& options,
                SparseCode& out) const;

  // Least squares of y on the given atoms (distinct, in range, linearly
  // independent; InvalidArgument otherwise). On the support OMP returned, it
  // reproduces OMP's values bit for bit. Returns ||y - D x||^2.
  double encode_with_support(const Eigen::Ref<const Eigen::VectorXd>& y,
                             std::span<const std::uint16_t> atoms, SparseCode& out,
                             OmpWorkspace& workspace) const;
  double encode_with_support(const Eigen::Ref<const Eigen::VectorXd>& y,
                             std::span<const std::uint16_t> atoms, SparseCode& out) const;

  // encode() of every column. signals: k by n. codes and residual_sq are
  // resized to n; results equal n separate encode() calls bit for bit.
  void encode_columns(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                      const OmpOptions& options, std::vector<SparseCode>& codes,
                      std::vector<double>& residual_sq, OmpWorkspace& workspace) const;

 private:
  void check_options(const OmpOptions& options) const;
  std::size_t support_limit(const OmpOptions& options) const;
  double signal_norm_sq(const double* y, Eigen::Index column) const;
  double pursue(const double* alpha0, double y_norm_sq, const OmpOptions& options,
                SparseCode& out, OmpWorkspace& workspace) const;
  int best_atom(const double* alpha, const double* weights, double negligible_gain) const;
  bool extend_cholesky(std::uint16_t atom, std::size_t size, OmpWorkspace& workspace) const;
  void solve_coefficients(std::size_t size, OmpWorkspace& workspace) const;
  void update_correlations(const double* alpha0, std::size_t size,
                           OmpWorkspace& workspace) const;

  Eigen::MatrixXd dictionary_;
  Eigen::MatrixXd gram_;
  std::vector<double> inverse_norm_sq_;  // 1 / G_jj, 0 for zero columns
  RowMajorAtoms rows_;
};

}  // namespace sspc::engine
