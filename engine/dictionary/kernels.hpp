#pragma once
// Dense kernels with a fixed summation order. Every result depends only on
// IEEE double arithmetic in the order written here, never on alignment,
// vector width or cache sizes (Eigen's products pick blockings at run time),
// so dictionaries and codes are bit-identical across runs and machines. The
// build never enables fast-math or FMA contraction, so the compiler may
// vectorise these loops but not reorder their sums.
#include <cstddef>

namespace sspc::engine::kernels {

// Sum of a[i]*b[i] over four interleaved partial sums, combined as
// (s0 + s1) + (s2 + s3).
inline double dot(const double* a, const double* b, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  if (i < n) s0 += a[i] * b[i];
  if (i + 1 < n) s1 += a[i + 1] * b[i + 1];
  if (i + 2 < n) s2 += a[i + 2] * b[i + 2];
  return (s0 + s1) + (s2 + s3);
}

// y += alpha * x, element by element.
inline void axpy(double alpha, const double* x, double* y, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] += alpha * x[i];
}

// Sum of column[i]*y[i] for i = 0..n-1 in that order: the order the blocked
// correlation in RowMajorAtoms uses, so single-atom and blocked correlations
// agree bit for bit.
inline double sequential_dot(const double* column, const double* y, std::size_t n) {
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += column[i] * y[i];
  return sum;
}

}  // namespace sspc::engine::kernels
