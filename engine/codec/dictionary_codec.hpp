#pragma once
// The dictionary blob: atoms quantized on a fixed grid and coded with a
// predictor that follows the radial pattern (atoms are smooth over rings and
// angles, so residuals are small). The encoder codes its patches against the
// *decoded* atoms, never the learned ones, so both sides agree exactly.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace sspc::engine {

struct EncodedDictionary {
  std::vector<std::uint8_t> bytes;
  Eigen::MatrixXd atoms;  // k by d, what the decoder will rebuild
  int bits = 0;           // precision of one atom sample (the parameters' dictionary bits)
};

// atoms: k by d with k = bins^2; bits: precision of one atom sample.
EncodedDictionary encode_dictionary(const Eigen::MatrixXd& atoms, int bins, int bits);

// Throws Corrupted / Truncated / LimitExceeded naming the dictionary blob.
Eigen::MatrixXd decode_dictionary(std::span<const std::uint8_t> bytes, int bins,
                                  int bits, int max_atoms);

}  // namespace sspc::engine
