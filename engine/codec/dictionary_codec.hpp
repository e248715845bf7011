#pragma once
// The dictionary blob: atoms quantized on a fixed grid and coded with a
// predictor that follows the radial pattern (atoms are smooth over rings and
// angles, so residuals are small). The encoder codes its patches against the
// *decoded* atoms, never the learned ones, so both sides agree exactly.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"

namespace sspc::engine {

// How a blob codes the samples of its atoms. Planar: each sample predicted
// from its ring and angle neighbours (parameters before "SPP8"). WithFits:
// after a mode bit, an atom either so or as the least-squares fit of the
// analytic atoms (analytic_atoms.hpp: constant, tilts, curvatures) plus
// each sample's residual from it, whichever the encoder finds shorter
// ("SPP8"). The atoms themselves are the same either way.
enum class DictionaryLayout : std::uint8_t { Planar, WithFits };

// The layout the parameters say.
inline DictionaryLayout dictionary_layout(const CodecParameters& p) {
  return p.dictionary_fits ? DictionaryLayout::WithFits : DictionaryLayout::Planar;
}

struct EncodedDictionary {
  std::vector<std::uint8_t> bytes;
  Eigen::MatrixXd atoms;  // k by d, what the decoder will rebuild
  int bits = 0;           // precision of one atom sample (the parameters' dictionary bits)
};

// atoms: k by d with k = bins^2; bits: precision of one atom sample.
EncodedDictionary encode_dictionary(const Eigen::MatrixXd& atoms, int bins, int bits,
                                    DictionaryLayout layout = DictionaryLayout::Planar);

// Throws Corrupted / Truncated / LimitExceeded naming the dictionary blob.
Eigen::MatrixXd decode_dictionary(std::span<const std::uint8_t> bytes, int bins, int bits, int max_atoms,
                                  DictionaryLayout layout = DictionaryLayout::Planar);

}  // namespace sspc::engine
