#pragma once
// Dense kernels with a fixed summation order. Every result depends only on
// IEEE double arithmetic in the order written here, never on alignment,
// vector width or cache sizes (Eigen's products pick blockings at run time),
// so dictionaries and codes are bit-identical across runs and machines.
#include <cstddef>

namespace sspc::engine::kernels {

// Sum of a[i]*b[i] over four interleaved partial sums, combined as
// (s0 + s1) + (s2 + s3).
double dot(const double* a, const double* b, std::size_t n);

// y += alpha * x, element by element.
void axpy(double alpha, const double* x, double* y, std::size_t n);

// Sum of column[i]*y[i] for i = 0..n-1 in that order: the same order the
// blocked correlation in RowMajorAtoms uses, so single-atom and blocked
// correlations agree bit for bit.
double sequential_dot(const double* column, const double* y, std::size_t n);

}  // namespace sspc::engine::kernels
