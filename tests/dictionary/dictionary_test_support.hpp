#pragma once
// Shared fixtures for the dictionary tests: seeded random problems and
// brute-force oracles built on Eigen's dense solvers.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "engine/dictionary/prng.hpp"
#include "engine/dictionary/sparse_code.hpp"

namespace sspc::engine::testing {

inline Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Xoshiro256& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = rng.symmetric();
  }
  return m;
}

// Approximately standard normal (Irwin-Hall sum of 12 uniforms).
inline double normal(Xoshiro256& rng) {
  double sum = 0.0;
  for (int i = 0; i < 12; ++i) sum += rng.uniform();
  return sum - 6.0;
}

inline Eigen::MatrixXd random_unit_dictionary(Eigen::Index k, Eigen::Index d, Xoshiro256& rng) {
  Eigen::MatrixXd dictionary(k, d);
  for (Eigen::Index j = 0; j < d; ++j) {
    for (Eigen::Index i = 0; i < k; ++i) dictionary(i, j) = normal(rng);
    dictionary.col(j).normalize();
  }
  return dictionary;
}

// Least squares of y on the listed columns, by column-pivoted QR.
inline Eigen::VectorXd least_squares(const Eigen::MatrixXd& dictionary,
                                     const std::vector<int>& support, const Eigen::VectorXd& y) {
  if (support.empty()) return Eigen::VectorXd(0);
  Eigen::MatrixXd sub(dictionary.rows(), static_cast<Eigen::Index>(support.size()));
  for (std::size_t t = 0; t < support.size(); ++t) {
    sub.col(static_cast<Eigen::Index>(t)) = dictionary.col(support[t]);
  }
  return sub.colPivHouseholderQr().solve(y);
}

inline double dense_residual_sq(const Eigen::MatrixXd& dictionary,
                                const std::vector<int>& support, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& y) {
  Eigen::VectorXd r = y;
  for (std::size_t t = 0; t < support.size(); ++t) {
    r -= x(static_cast<Eigen::Index>(t)) * dictionary.col(support[t]);
  }
  return r.squaredNorm();
}

// Calls visit(support) for every increasing subset of {0..d-1} of size <= max_size.
inline void for_each_support(int d, int max_size,
                             const std::function<void(const std::vector<int>&)>& visit) {
  std::vector<int> support;
  std::function<void(int)> recurse = [&](int first) {
    visit(support);
    if (static_cast<int>(support.size()) == max_size) return;
    for (int j = first; j < d; ++j) {
      support.push_back(j);
      recurse(j + 1);
      support.pop_back();
    }
  };
  recurse(0);
}

inline std::vector<int> support_of(const SparseCode& code) {
  return std::vector<int>(code.atoms.begin(), code.atoms.end());
}

// Signals y_i = D* x_i + noise with `sparsity` atoms per signal, coefficient
// magnitudes in [0.5, 1.5) with random signs. hidden: k by d*; out: k by n.
inline Eigen::MatrixXd sparse_signals(const Eigen::MatrixXd& hidden, Eigen::Index n,
                                      int sparsity, double noise_sigma, Xoshiro256& rng) {
  const Eigen::Index k = hidden.rows();
  const auto d = static_cast<std::uint64_t>(hidden.cols());
  Eigen::MatrixXd signals(k, n);
  std::vector<std::uint64_t> chosen;
  for (Eigen::Index i = 0; i < n; ++i) {
    chosen.clear();
    while (static_cast<int>(chosen.size()) < sparsity) {
      const std::uint64_t j = rng.below(d);
      bool fresh = true;
      for (std::uint64_t c : chosen) fresh = fresh && c != j;
      if (fresh) chosen.push_back(j);
    }
    Eigen::VectorXd y = Eigen::VectorXd::Zero(k);
    for (std::uint64_t j : chosen) {
      const double magnitude = 0.5 + rng.uniform();
      const double value = (rng.next() & 1) ? magnitude : -magnitude;
      y += value * hidden.col(static_cast<Eigen::Index>(j));
    }
    for (Eigen::Index s = 0; s < k; ++s) y(s) += noise_sigma * normal(rng);
    signals.col(i) = y;
  }
  return signals;
}

}  // namespace sspc::engine::testing
