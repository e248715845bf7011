#include "engine/dictionary/correlation.hpp"

namespace sspc::engine {
namespace {

// Accumulates `Signals` correlations over `Width` consecutive atoms. Each
// accumulator starts at 0.0 and adds row[a] * y[i] for i ascending.
template <std::size_t Signals, std::size_t Width>
void correlate_tile(const double* rows, std::size_t samples, std::size_t stride,
                    std::size_t first_atom, const double* const* ys,
                    double* const* alphas) {
  double acc[Signals][Width] = {};
  const double* row = rows + first_atom;
  for (std::size_t i = 0; i < samples; ++i, row += stride) {
    for (std::size_t s = 0; s < Signals; ++s) {
      const double v = ys[s][i];
      for (std::size_t a = 0; a < Width; ++a) acc[s][a] += row[a] * v;
    }
  }
  for (std::size_t s = 0; s < Signals; ++s) {
    for (std::size_t a = 0; a < Width; ++a) alphas[s][first_atom + a] = acc[s][a];
  }
}

}  // namespace

RowMajorAtoms::RowMajorAtoms(const Eigen::MatrixXd& dictionary)
    : signal_size_(static_cast<std::size_t>(dictionary.rows())),
      atom_count_(static_cast<std::size_t>(dictionary.cols())),
      padded_atoms_((atom_count_ + kAtomPadding - 1) / kAtomPadding * kAtomPadding),
      rows_(signal_size_ * padded_atoms_, 0.0) {
  for (std::size_t j = 0; j < atom_count_; ++j) {
    const double* column = dictionary.data() + j * signal_size_;
    for (std::size_t i = 0; i < signal_size_; ++i) rows_[i * padded_atoms_ + j] = column[i];
  }
}

void RowMajorAtoms::correlate(const double* y, double* alpha) const {
  const double* const ys[1] = {y};
  double* const alphas[1] = {alpha};
  for (std::size_t j = 0; j < padded_atoms_; j += kAtomPadding) {
    correlate_tile<1, kAtomPadding>(rows_.data(), signal_size_, padded_atoms_, j, ys,
                                    alphas);
  }
}

void RowMajorAtoms::correlate_block(const double* const* ys, double* const* alphas) const {
  constexpr std::size_t kWidth = 4;
  static_assert(kAtomPadding % kWidth == 0);
  for (std::size_t j = 0; j < padded_atoms_; j += kWidth) {
    correlate_tile<kSignalBlock, kWidth>(rows_.data(), signal_size_, padded_atoms_, j,
                                         ys, alphas);
  }
}

}  // namespace sspc::engine
