#pragma once
// How many atoms the dictionary holds. Each atom is a fixed cost of the file
// (about 75 bytes of blob at 7 bits) and a decision in every patch's
// coefficients; what it saves, in error and in coefficients, grows with the
// patches it serves. At a large --error a file has few patches and a dozen
// atoms cost more than they save; a city of 30,000 patches pays for 32.
// The count is chosen as the precision is (dictionary_precision.hpp): each
// candidate is stored at its own precision, the training patches are coded
// over it as a file codes them, and the least error plus lambda times bits
// wins, lambda the price the coefficient quantizer itself pays for error
// with bits. The default's count is learned as it always was; a smaller
// candidate is its most used atoms, learned a little further on a sample
// of the patches, and only the one chosen is learned in full.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/dictionary_codec.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

struct DictionarySizeInput {
  const Eigen::MatrixXd& signals;   // the training patches' weighted heights, k by n, n >= 1
  const Eigen::MatrixXd& analytic;  // the atoms a dictionary starts from, lowest degree first (k by m)
  int bins = 0;                     // k = bins^2
  double patches = 0;               // patches the whole file is expected to code
  double coefficient_step = 0;      // the codec's step of coefficient levels
  double dead_zone = 0;             // and its dead zone
  double omp_error = 0;             // per-sample RMS at which a patch's pursuit stops
  double target_error = 0;          // E, the accuracy asked for
  int sparsity = 0;                 // most atoms per patch (all of a smaller dictionary)
  std::optional<int> dictionary_bits;  // given: every candidate's precision
  int iterations = 0;               // K-SVD sweeps
  bool grow = false;                // K-SVD's growth (up to each candidate's count)
  double radius_growth = 1;         // R over the density's radius, from the error (RadiusGrowth::factor)
  DictionaryLayout layout = DictionaryLayout::Planar;  // of the blob each candidate is priced and stored in
};

// A candidate's estimated cost of the whole file's patches, in squared
// weighted-height units: patches * (w * mean squared error of a training
// patch coded over the stored atoms + lambda * its coefficient bits) +
// lambda * the blob's bits, lambda = 2 ln 2 * step^2 / 12 per bit, the
// error's weight w = error_weight(radius_growth).
struct DictionaryCost {
  double distortion = 0;        // per patch
  double coefficient_bits = 0;  // per patch
  double blob_bits = 0;
  double total = 0;
};

struct SizedDictionary {
  EncodedDictionary stored;
  double rms = 0;  // RMS residual of the training patches over the learned atoms
};

// The weight of the training patches' error in a candidate's cost where R
// has grown by `radius_growth`: 4 up to R's doubling (8 times the noise),
// then falling as radius_growth^-2.5.
double error_weight(double radius_growth);

// The counts tried for a file whose default is `most`, ascending: those of
// 4, 6, 8 and 12 below `most` and not below `fewest`, then `most`.
std::vector<int> atom_count_candidates(int most, int fewest);

// The cost above of `stored` for the training patches. Throws
// InvalidArgument on inconsistent sizes.
DictionaryCost dictionary_cost(const DictionarySizeInput& input, const EncodedDictionary& stored,
                               const PieceRunner& run = {});

// The dictionary of the count in `counts` (ascending, at least one) of
// least cost, ties to more atoms, at its chosen precision unless given
// (choose_dictionary_bits). The largest count is learned by K-SVD from the
// analytic atoms; alone, it is not priced.
SizedDictionary learn_sized_dictionary(const DictionarySizeInput& input, std::span<const int> counts,
                                       const PieceRunner& run = {});

}  // namespace sspc::engine
