#pragma once
// How finely the dictionary's samples are stored. The blob is a fixed cost
// (about 900 bytes for 12 atoms at 7 bits), so on a small file or at a
// large --error it can cost more than every coefficient together, while on
// a city of a million patches it is nothing. Coarser atoms add error to
// every patch that uses them. The precision is chosen where the two balance:
// the bits saved against the error added, weighed at the price the
// coefficient quantizer itself pays for error with bits.
#include <span>

#include <Eigen/Core>

#include "engine/codec/dictionary_codec.hpp"
#include "engine/dictionary/sparse_code.hpp"

namespace sspc::engine {

constexpr int kFewestDictionaryBits = 3;
constexpr int kMostDictionaryBits = 7;  // the fixed precision of files before the choice

struct DictionaryPrecisionInput {
  const Eigen::MatrixXd& atoms;        // k by d, as learned (unit-norm columns)
  std::span<const SparseCode> codes;   // the training patches' codes over atoms
  int bins = 0;                        // k = bins^2
  double patches = 0;                  // patches the whole file is expected to code
  double coefficient_step = 0;         // the codec's step of coefficient levels
  double target_error = 0;             // E, the accuracy asked for
  DictionaryLayout layout = DictionaryLayout::Planar;  // of the blob whose bits are priced
};

// The bits in [kFewestDictionaryBits, kMostDictionaryBits] that minimise
// a quarter of patches * (error the stored atoms add to a patch, squared,
// the codes held fixed) plus lambda * (blob bits), lambda the slope of the coefficient quantizer's
// distortion-rate curve, 2 ln 2 * step^2 / 12 per bit. Ties go to more bits.
// Coarser precisions stop where the atoms would add more than half of E to
// a patch's RMS error.
// Throws InvalidArgument on inconsistent sizes or no codes.
int choose_dictionary_bits(const DictionaryPrecisionInput& input);

}  // namespace sspc::engine
