#include "engine/dictionary/sparse_code.hpp"

#include <string>

#include "engine/dictionary/kernels.hpp"
#include "error/error.hpp"

namespace sspc::engine {

void validate_code(const SparseCode& code, Eigen::Index atom_count) {
  if (code.atoms.size() != code.values.size()) {
    throw Error(ErrorCode::InvalidArgument,
                "sparse code: " + std::to_string(code.atoms.size()) + " atoms but " +
                    std::to_string(code.values.size()) + " values");
  }
  for (std::size_t t = 0; t < code.atoms.size(); ++t) {
    if (code.atoms[t] >= atom_count) {
      throw Error(ErrorCode::InvalidArgument,
                  "sparse code: entry " + std::to_string(t) + " names atom " +
                      std::to_string(code.atoms[t]) + " of a dictionary with " +
                      std::to_string(atom_count) + " atoms");
    }
  }
}

void reconstruct(const Eigen::MatrixXd& dictionary, const SparseCode& code,
                 Eigen::VectorXd& out) {
  validate_code(code, dictionary.cols());
  const auto k = static_cast<std::size_t>(dictionary.rows());
  out.setZero(dictionary.rows());
  for (std::size_t t = 0; t < code.atoms.size(); ++t) {
    kernels::axpy(code.values[t], dictionary.col(code.atoms[t]).data(), out.data(), k);
  }
}

Eigen::VectorXd reconstruct(const Eigen::MatrixXd& dictionary, const SparseCode& code) {
  Eigen::VectorXd out;
  reconstruct(dictionary, code, out);
  return out;
}

void residual(const Eigen::MatrixXd& dictionary, const SparseCode& code,
              const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::VectorXd& out) {
  validate_code(code, dictionary.cols());
  if (y.size() != dictionary.rows()) {
    throw Error(ErrorCode::InvalidArgument,
                "sparse code residual: signal has " + std::to_string(y.size()) +
                    " samples, atoms have " + std::to_string(dictionary.rows()));
  }
  const auto k = static_cast<std::size_t>(dictionary.rows());
  out = y;
  for (std::size_t t = 0; t < code.atoms.size(); ++t) {
    kernels::axpy(-code.values[t], dictionary.col(code.atoms[t]).data(), out.data(), k);
  }
}

double residual_norm_sq(const Eigen::MatrixXd& dictionary, const SparseCode& code,
                        const Eigen::Ref<const Eigen::VectorXd>& y) {
  Eigen::VectorXd r;
  residual(dictionary, code, y, r);
  return kernels::dot(r.data(), r.data(), static_cast<std::size_t>(r.size()));
}

}  // namespace sspc::engine
