// Arbitrary bytes as a dictionary blob, in either layout: the first byte
// chooses the grid, the precision and the layout, the rest is the blob.
// Decoding either throws sspc::Error or gives atoms of the asked shape
// whose columns are of unit (or zero) norm.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine/codec/dictionary_codec.hpp"
#include "error/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  constexpr int kBins[] = {4, 8, 16, 32};
  const int bins = kBins[data[0] & 3];
  const int bits = 2 + ((data[0] >> 2) & 15) % 15;  // 2..16
  const auto layout = (data[0] & 0x40) ? sspc::engine::DictionaryLayout::WithFits : sspc::engine::DictionaryLayout::Planar;
  constexpr int kMostAtoms = 64;
  Eigen::MatrixXd atoms;
  try {
    atoms = sspc::engine::decode_dictionary({data + 1, size - 1}, bins, bits, kMostAtoms, layout);
  } catch (const sspc::Error&) {
    return 0;
  }
  if (atoms.rows() != bins * bins || atoms.cols() < 1 || atoms.cols() > kMostAtoms) __builtin_trap();
  for (Eigen::Index c = 0; c < atoms.cols(); ++c) {
    const double n = atoms.col(c).norm();
    if (!(n == 0 || std::abs(n - 1) < 1e-9)) __builtin_trap();
  }
  return 0;
}
