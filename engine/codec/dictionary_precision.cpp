#include "engine/codec/dictionary_precision.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/codec/dictionary_codec.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// The added error is measured with the learned codes held fixed; the
// encoder codes every patch afresh over the stored atoms, which takes back
// most of it. A quarter: on the tuning half of bench/clouds-split.txt a
// weight of 1 chose finer atoms than paid (BD-rate on D2 -4.1 % near the
// noise floor against -5.2 % for 1/4), and 1/4 and 1/16 chose alike.
constexpr double kRefitShare = 0.25;

// Whatever the bytes it saves, the stored atoms' rounding may add at most
// this share of the error asked for to a patch (RMS per sample, the codes
// held fixed): --error stays the accuracy the file meets.
constexpr double kMostAddedErrorShare = 0.5;

// Mean over the codes of ||delta x||^2, as x^T (delta^T delta) x: the d by d
// Gram matrix once, then each sparse code's few terms.
double mean_added_error(const Eigen::MatrixXd& delta, std::span<const SparseCode> codes) {
  const Eigen::MatrixXd gram = delta.transpose() * delta;
  double sum = 0;
  for (const SparseCode& c : codes)
    for (std::size_t i = 0; i < c.atoms.size(); ++i)
      for (std::size_t j = 0; j < c.atoms.size(); ++j)
        sum += c.values[i] * c.values[j] * gram(c.atoms[i], c.atoms[j]);
  return sum / static_cast<double>(codes.size());
}

}  // namespace

int choose_dictionary_bits(const DictionaryPrecisionInput& in) {
  const Eigen::Index k = in.atoms.rows();
  if (k != Eigen::Index{in.bins} * in.bins || in.codes.empty() || !(in.coefficient_step > 0) ||
      !(in.patches >= 0) || !(in.target_error > 0))
    throw Error(ErrorCode::InvalidArgument, "dictionary precision: inconsistent training set");
  for (const SparseCode& c : in.codes) validate_code(c, in.atoms.cols());
  // A uniform quantizer of step s, entropy coded, trades error for bits at
  // dD/dR = -2 ln 2 * s^2 / 12 per coefficient (high-rate theory). The
  // added error below is a bound, weighed down by kRefitShare.
  const double lambda = 2 * std::numbers::ln2 * in.coefficient_step * in.coefficient_step / 12;
  int best = kMostDictionaryBits;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int bits = kMostDictionaryBits; bits >= kFewestDictionaryBits; --bits) {
    const EncodedDictionary stored = encode_dictionary(in.atoms, in.bins, bits, in.layout);
    // The codes held fixed: the encoder refits over the stored atoms, so
    // this is an upper bound on the error they add.
    const double added_per_patch = mean_added_error(stored.atoms - in.atoms, in.codes);
    const double added_rms = std::sqrt(added_per_patch / static_cast<double>(k));
    if (bits < kMostDictionaryBits && added_rms > kMostAddedErrorShare * in.target_error) break;
    const double blob_bits = 8.0 * static_cast<double>(stored.bytes.size());
    const double cost = kRefitShare * in.patches * added_per_patch + lambda * blob_bits;
    if (cost < best_cost) {
      best_cost = cost;
      best = bits;
    }
  }
  return best;
}

}  // namespace sspc::engine
