#pragma once
// alpha = D^T y for one or several signals at a time. D is stored row by row
// (sample-major) and padded to a multiple of kAtomPadding atoms so the inner
// loop runs over contiguous atoms with the accumulators in registers; each
// alpha_j is still the plain sum over samples i = 0..k-1 in that order, so
// the blocking never changes a single bit of the result.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace sspc::engine {

class RowMajorAtoms {
 public:
  static constexpr std::size_t kAtomPadding = 16;
  static constexpr std::size_t kSignalBlock = 6;

  RowMajorAtoms() = default;
  // dictionary: k by d.
  explicit RowMajorAtoms(const Eigen::MatrixXd& dictionary);

  std::size_t signal_size() const { return signal_size_; }
  std::size_t atom_count() const { return atom_count_; }
  // d rounded up to kAtomPadding: the length of every alpha buffer.
  std::size_t padded_atoms() const { return padded_atoms_; }

  // y: k samples. alpha: padded_atoms() values; entries past d are zero.
  void correlate(const double* y, double* alpha) const;
  // kSignalBlock signals at once; ys[s] has k samples, alphas[s] holds
  // padded_atoms() values.
  void correlate_block(const double* const* ys, double* const* alphas) const;

 private:
  std::size_t signal_size_ = 0;
  std::size_t atom_count_ = 0;
  std::size_t padded_atoms_ = 0;
  std::vector<double> rows_;  // k by padded_atoms_, row-major, zero padding
};

}  // namespace sspc::engine
