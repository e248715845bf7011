#pragma once
// A sparse combination of dictionary atoms, x with ||x||_0 = atoms.size().
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace sspc::engine {

struct SparseCode {
  std::vector<std::uint16_t> atoms;  // column indices into D, in selection order
  std::vector<double> values;        // coefficient of each listed atom
};

// Throws InvalidArgument unless atoms and values have equal length and every
// atom is below atom_count.
void validate_code(const SparseCode& code, Eigen::Index atom_count);

// out = D x.  D: k by d.  out: resized to k.
void reconstruct(const Eigen::MatrixXd& dictionary, const SparseCode& code,
                 Eigen::VectorXd& out);
Eigen::VectorXd reconstruct(const Eigen::MatrixXd& dictionary, const SparseCode& code);

// out = y - D x, formed explicitly.  y: k.  out: resized to k.
void residual(const Eigen::MatrixXd& dictionary, const SparseCode& code,
              const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::VectorXd& out);

// ||y - D x||^2, formed explicitly (no Gram shortcut).
double residual_norm_sq(const Eigen::MatrixXd& dictionary, const SparseCode& code,
                        const Eigen::Ref<const Eigen::VectorXd>& y);

}  // namespace sspc::engine
