#include "engine/codec/dictionary_size.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/codec/coefficient_quantizer.hpp"
#include "engine/codec/dictionary_precision.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// Counts below the default: each about a half octave below the next, down
// to the fewest that still hold a plane and its tilts.
constexpr int kSmallerCounts[] = {4, 6, 8, 12};

// Training patches coded per piece of parallel work.
constexpr std::size_t kPatchesPerPiece = 256;

// Figures below: BD-rate on D2 over the whole sweep of the tuning half of
// bench/clouds-split.txt (the mean of its clouds but `simple`), where the
// rule runs (streaming/dictionary_pass.cpp), from runs at each count.

// The candidates are priced on every few training patches, at most this
// many: 512 lost near the noise floor on the merged bunny (+0.9 %).
constexpr Eigen::Index kPricedPatches = 1024;

// A smaller candidate is its pruned atoms learned this many K-SVD sweeps
// further on the priced patches before it is priced: pruned atoms alone
// price it too high. None -3.9 %, one -4.1 %, two -4.3 %; five -4.8 %, at
// two and a half times the sweeps' time.
constexpr int kPricingSweeps = 2;

// Near the noise the patches' error weighs four times the quantizer's
// price of it: there the training error of a smaller dictionary understates
// what the file's D2 loses. Weights of 1, 2 and 3 gained more (-5.3, -5.1,
// -4.5 %) but lost near the noise floor on a bunny scan (+0.9 to +1.4 %);
// 4 lost on none; 5 and 6 gained less (-4.2, -3.8 %).
constexpr double kErrorWeight = 4;

// Where R has grown it is the other way round: the smaller count, learned
// in full on all the training patches, and the file's wider and fewer
// patches lose much less D2 than its error on the priced patches says
// (autzen at 16 times its noise: 4 atoms 2,116 bytes at 59.58 dB, 6 atoms
// 2,307 at 59.51, where weight 4 took 8). Past R's doubling (8 times the
// noise) the weight falls as growth^-2.5: -1.2 % on top of weight 4, no
// cloud worse on D2 or D1. As growth^-2 (1 / E) -1.1 %, as growth^-3
// -1.2 % (KITTI +0.2 %), as growth^-1 -0.2 %; as growth^-2 from R's growth
// by 1.4 or 1.7, -1.1 to -1.2 % but +0.9 % near the floor on bun000, from
// 2.8 -0.7 %. Pricing instead the points a candidate's misfit would send
// to the direct layer (its training samples past the direct distance, at
// 4 to 64 bits a point, the error at weight 1 to 3) took more atoms, not
// fewer: +0.0 to +2.8 % against weight 4 alone.
constexpr double kFullWeightGrowth = 2;
constexpr double kWeightFall = 2.5;

void check(const DictionarySizeInput& in) {
  if (in.signals.cols() < 1 || in.signals.rows() != Eigen::Index{in.bins} * in.bins ||
      in.analytic.rows() != in.signals.rows() || !(in.coefficient_step > 0) || !(in.patches >= 0) ||
      !(in.target_error > 0) || in.sparsity < 1 || !(in.radius_growth >= 1))
    throw Error(ErrorCode::InvalidArgument, "dictionary size: inconsistent training set");
}

double lambda_of(double step) { return 2 * std::numbers::ln2 * step * step / 12; }

KsvdOptions ksvd_options(const DictionarySizeInput& in, int atoms, int iterations) {
  KsvdOptions ksvd;
  ksvd.atoms = atoms;
  ksvd.sparsity = std::min(in.sparsity, atoms);
  ksvd.iterations = iterations;
  ksvd.target_rms = in.omp_error;
  ksvd.grow = in.grow;
  ksvd.max_atoms = atoms;
  ksvd.grow_target_rms = in.omp_error;
  return ksvd;
}

EncodedDictionary stored_at_chosen_bits(const DictionarySizeInput& in, const Eigen::MatrixXd& atoms,
                                        std::span<const SparseCode> codes) {
  const int bits = in.dictionary_bits ? *in.dictionary_bits
                                      : choose_dictionary_bits({.atoms = atoms,
                                                                .codes = codes,
                                                                .bins = in.bins,
                                                                .patches = in.patches,
                                                                .coefficient_step = in.coefficient_step,
                                                                .target_error = in.target_error,
                                                                .layout = in.layout});
  return encode_dictionary(atoms, in.bins, bits, in.layout);
}

// Atoms by the energy of their coefficients over the codes, most first,
// ties to the lower index.
std::vector<Eigen::Index> atoms_by_energy(std::span<const SparseCode> codes, Eigen::Index atoms) {
  std::vector<double> energy(static_cast<std::size_t>(atoms), 0.0);
  for (const SparseCode& c : codes)
    for (std::size_t i = 0; i < c.atoms.size(); ++i) energy[c.atoms[i]] += c.values[i] * c.values[i];
  std::vector<Eigen::Index> order(static_cast<std::size_t>(atoms));
  for (Eigen::Index a = 0; a < atoms; ++a) order[static_cast<std::size_t>(a)] = a;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return energy[static_cast<std::size_t>(a)] > energy[static_cast<std::size_t>(b)];
  });
  return order;
}

// The `count` most used of the learned atoms, in their learned order.
Eigen::MatrixXd pruned_atoms(const Eigen::MatrixXd& learned, std::span<const Eigen::Index> by_energy, int count) {
  std::vector<Eigen::Index> kept(by_energy.begin(), by_energy.begin() + count);
  std::sort(kept.begin(), kept.end());
  Eigen::MatrixXd atoms(learned.rows(), count);
  for (int c = 0; c < count; ++c) atoms.col(c) = learned.col(kept[static_cast<std::size_t>(c)]);
  return atoms;
}

// Every few training patches, at most kPricedPatches of them.
Eigen::MatrixXd priced_patches(const Eigen::MatrixXd& signals) {
  const Eigen::Index stride = (signals.cols() + kPricedPatches - 1) / kPricedPatches;
  Eigen::MatrixXd priced(signals.rows(), (signals.cols() + stride - 1) / stride);
  for (Eigen::Index i = 0; i < priced.cols(); ++i) priced.col(i) = signals.col(i * stride);
  return priced;
}

// dictionary_cost over `signals`, columns of in.signals (the priced ones),
// in.signals standing for them in every other respect.
DictionaryCost cost_over(const DictionarySizeInput& in, const Eigen::MatrixXd& signals, const EncodedDictionary& stored,
                         const PieceRunner& run) {
  if (stored.atoms.rows() != signals.rows() || stored.atoms.cols() < 1 || signals.cols() < 1)
    throw Error(ErrorCode::InvalidArgument, "dictionary size: the stored atoms do not fit the patches");
  const BatchOmp omp(stored.atoms);
  const CoefficientQuantizer quantizer(in.coefficient_step, in.dead_zone);
  const auto samples = static_cast<double>(signals.rows());
  OmpOptions options;
  options.max_atoms = std::min<int>(in.sparsity, static_cast<int>(stored.atoms.cols()));
  options.target_residual_sq = samples * in.omp_error * in.omp_error;
  const auto n = static_cast<std::size_t>(signals.cols());
  std::vector<QuantizedCode> codes(n);
  std::vector<double> error_sq(n);
  const ItemPieces pieces{n, kPatchesPerPiece};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    OmpWorkspace workspace;
    SparseCode code;
    for (std::size_t i = pieces.begin(p); i < pieces.end(p); ++i) {
      const auto y = signals.col(static_cast<Eigen::Index>(i));
      codes[i] = quantized_patch_code(omp, y, options, quantizer, code, workspace);
      error_sq[i] = residual_norm_sq(stored.atoms, quantizer.dequantize(codes[i]), y);
    }
  });
  DictionaryCost cost;
  for (const double e : error_sq) cost.distortion += e;
  cost.distortion /= static_cast<double>(n);
  cost.coefficient_bits = 8.0 * static_cast<double>(coefficient_stream_bytes(codes, static_cast<int>(stored.atoms.cols()))) /
                          static_cast<double>(n);
  cost.blob_bits = 8.0 * static_cast<double>(stored.bytes.size());
  const double lambda = lambda_of(in.coefficient_step);
  // The training patches stand for the file's, and are all of a small one.
  const double patches = std::max(in.patches, static_cast<double>(n));
  cost.total = patches * (error_weight(in.radius_growth) * cost.distortion + lambda * cost.coefficient_bits) +
               lambda * cost.blob_bits;
  return cost;
}

}  // namespace

double error_weight(double radius_growth) {
  const double over = radius_growth / kFullWeightGrowth;
  return over > 1 ? kErrorWeight * std::pow(over, -kWeightFall) : kErrorWeight;
}

std::vector<int> atom_count_candidates(int most, int fewest) {
  std::vector<int> counts;
  for (const int c : kSmallerCounts)
    if (c >= fewest && c < most) counts.push_back(c);
  counts.push_back(most);
  return counts;
}

DictionaryCost dictionary_cost(const DictionarySizeInput& in, const EncodedDictionary& stored, const PieceRunner& run) {
  check(in);
  return cost_over(in, in.signals, stored, run);
}

SizedDictionary learn_sized_dictionary(const DictionarySizeInput& in, std::span<const int> counts,
                                       const PieceRunner& run) {
  check(in);
  if (counts.empty() || !std::is_sorted(counts.begin(), counts.end()) || counts.front() < 1)
    throw Error(ErrorCode::InvalidArgument, "dictionary size: no ascending atom counts to choose from");
  const int most = counts.back();
  const Eigen::MatrixXd initial = in.analytic.leftCols(std::min<Eigen::Index>(in.analytic.cols(), most));
  KsvdResult learned = learn_dictionary(in.signals, ksvd_options(in, most, in.iterations), &initial, run);
  EncodedDictionary full = stored_at_chosen_bits(in, learned.dictionary, learned.codes);
  if (counts.size() == 1) return {std::move(full), learned.rms};
  // The smaller candidates are the learned atoms most used; only the one
  // chosen is learned in full. Larger counts are priced first: a tie keeps
  // more atoms.
  const Eigen::MatrixXd priced = priced_patches(in.signals);
  const std::vector<Eigen::Index> by_energy = atoms_by_energy(learned.codes, learned.dictionary.cols());
  int best = most;
  double best_cost = cost_over(in, priced, full, run).total;
  for (auto atoms = counts.rbegin() + 1; atoms != counts.rend(); ++atoms) {
    const Eigen::MatrixXd pruned = pruned_atoms(learned.dictionary, by_energy, *atoms);
    const KsvdResult quick = learn_dictionary(priced, ksvd_options(in, *atoms, kPricingSweeps), &pruned, run);
    const double cost = cost_over(in, priced, stored_at_chosen_bits(in, quick.dictionary, quick.codes), run).total;
    if (cost < best_cost) {
      best_cost = cost;
      best = *atoms;
    }
  }
  if (best == most) return {std::move(full), learned.rms};
  const Eigen::MatrixXd start = pruned_atoms(learned.dictionary, by_energy, best);
  KsvdResult refined = learn_dictionary(in.signals, ksvd_options(in, best, in.iterations), &start, run);
  return {stored_at_chosen_bits(in, refined.dictionary, refined.codes), refined.rms};
}

}  // namespace sspc::engine
