// The dictionary's atom count: fewer atoms where a file's few patches cannot
// pay for a dozen, the default's count where many patches use them, the
// given count or precision kept, and a cost that is the sum of its parts.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/dictionary_precision.hpp"
#include "engine/codec/dictionary_size.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "error/error.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::atom_count_candidates;
using sspc::engine::DictionarySizeInput;
using sspc::engine::learn_sized_dictionary;

constexpr int kBins = 16;
constexpr int kDefaultCount = 12;

const sspc::engine::RadialGrid& grid() {
  static const sspc::engine::RadialGrid g(kBins, 1.0);
  return g;
}

// Weighted heights of `count` patches of a smooth surface: a plane, its
// curvature, a twist and an off-centre bump of random sizes, falling with
// their order, plus a little noise.
Eigen::MatrixXd smooth_patches(int count, double noise, std::uint64_t seed) {
  sspc::test::CloudRng rng(seed);
  Eigen::MatrixXd y(grid().samples(), count);
  for (int p = 0; p < count; ++p) {
    double a[8];
    for (int t = 0; t < 8; ++t) a[t] = rng.uniform(-1, 1) / (1 + t);
    const double bu = rng.uniform(-0.6, 0.6), bv = rng.uniform(-0.6, 0.6);
    for (int s = 0; s < grid().samples(); ++s) {
      const double u = grid().sample_u(s), v = grid().sample_v(s);
      const double bump = std::exp(-((u - bu) * (u - bu) + (v - bv) * (v - bv)) / 0.08);
      const double h = a[0] + a[1] * u + a[2] * v + a[3] * u * u + a[4] * u * v + a[5] * v * v +
                       a[6] * u * v * (u - v) + a[7] * bump + noise * rng.normal();
      y(s, p) = grid().weight(s) * h;
    }
  }
  return y;
}

const Eigen::MatrixXd& analytic() {
  static const Eigen::MatrixXd atoms = sspc::engine::analytic_atoms(grid());
  return atoms;
}

// The codec's shares of E: the coefficient step 0.8 E per sample, OMP's
// stop at half of E.
DictionarySizeInput input_for(const Eigen::MatrixXd& signals, double patches, double error) {
  return {.signals = signals,
          .analytic = analytic(),
          .bins = kBins,
          .patches = patches,
          .coefficient_step = 0.8 * error * kBins,
          .dead_zone = 0.2,
          .omp_error = 0.5 * error,
          .target_error = error,
          .sparsity = 8,
          .dictionary_bits = std::nullopt,
          .iterations = 5,
          .grow = false,
          .radius_growth = 1};
}

int chosen_count(const DictionarySizeInput& in) {
  const std::vector<int> counts = atom_count_candidates(kDefaultCount, 1);
  return static_cast<int>(learn_sized_dictionary(in, counts).stored.atoms.cols());
}

}  // namespace

TEST_CASE("the counts tried are the smaller steps and the default's, within the bounds given",
          "[codec][dictionary_size]") {
  CHECK(atom_count_candidates(12, 1) == std::vector<int>{4, 6, 8, 12});
  CHECK(atom_count_candidates(32, 1) == std::vector<int>{4, 6, 8, 12, 32});
  CHECK(atom_count_candidates(12, 8) == std::vector<int>{8, 12});
  CHECK(atom_count_candidates(7, 1) == std::vector<int>{4, 6, 7});
  CHECK(atom_count_candidates(3, 1) == std::vector<int>{3});
  CHECK(atom_count_candidates(12, 13) == std::vector<int>{12});
}

TEST_CASE("few patches at a large error take fewer atoms, many at a small error the default's count",
          "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(400, 0.002, 11);
  const int few = chosen_count(input_for(signals, 400, 0.05));
  const int many = chosen_count(input_for(signals, 1e7, 0.005));
  CAPTURE(few, many);
  CHECK(few < kDefaultCount);
  CHECK(many == kDefaultCount);
}

TEST_CASE("more patches never choose fewer atoms", "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(300, 0.002, 12);
  std::vector<int> by_size;
  for (double patches = 300; patches <= 3e7; patches *= 10) by_size.push_back(chosen_count(input_for(signals, patches, 0.05)));
  CAPTURE(by_size);
  CHECK(std::is_sorted(by_size.begin(), by_size.end()));
  CHECK(by_size.front() < by_size.back());
}

TEST_CASE("the error weighs four times its price up to R's doubling, then less as growth^-2.5",
          "[codec][dictionary_size]") {
  using sspc::engine::error_weight;
  CHECK(error_weight(1) == 4);
  CHECK(error_weight(1.5) == 4);
  CHECK(error_weight(2) == 4);
  CHECK(error_weight(4) == Approx(4 / std::pow(2, 2.5)));
  CHECK(error_weight(8) == Approx(4 / std::pow(4, 2.5)));
  for (double g = 1; g < 8; g *= 1.1) CHECK(error_weight(g * 1.1) <= error_weight(g));
}

TEST_CASE("the same patches take the same count up to R's doubling, and fewer atoms as R grows past it",
          "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(300, 0.002, 17);
  std::vector<int> by_growth;
  for (const double growth : {1.0, 2.0, 4.0, 8.0}) {
    DictionarySizeInput in = input_for(signals, 300, 0.05);
    in.radius_growth = growth;
    by_growth.push_back(chosen_count(in));
  }
  CAPTURE(by_growth);
  CHECK(by_growth[0] == by_growth[1]);
  CHECK(by_growth[2] < by_growth[1]);
  CHECK(by_growth[3] <= by_growth[2]);
}

TEST_CASE("one count is learned as the K-SVD and the precision rule alone learn it", "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(200, 0.002, 13);
  const DictionarySizeInput in = input_for(signals, 200, 0.05);
  const std::vector<int> one{kDefaultCount};
  const auto sized = learn_sized_dictionary(in, one);
  sspc::engine::KsvdOptions ksvd;
  ksvd.atoms = kDefaultCount;
  ksvd.sparsity = in.sparsity;
  ksvd.iterations = in.iterations;
  ksvd.target_rms = in.omp_error;
  ksvd.max_atoms = kDefaultCount;
  ksvd.grow_target_rms = in.omp_error;
  const Eigen::MatrixXd initial = analytic().leftCols(std::min<Eigen::Index>(analytic().cols(), kDefaultCount));
  const auto learned = sspc::engine::learn_dictionary(signals, ksvd, &initial);
  const int bits = sspc::engine::choose_dictionary_bits({.atoms = learned.dictionary,
                                                         .codes = learned.codes,
                                                         .bins = kBins,
                                                         .patches = in.patches,
                                                         .coefficient_step = in.coefficient_step,
                                                         .target_error = in.target_error});
  const auto expected = sspc::engine::encode_dictionary(learned.dictionary, kBins, bits);
  CHECK(sized.stored.bits == bits);
  CHECK(sized.stored.bytes == expected.bytes);
  CHECK(sized.rms == learned.rms);
}

TEST_CASE("a given precision is every candidate's", "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(300, 0.002, 14);
  for (const double patches : {300.0, 1e7}) {
    DictionarySizeInput in = input_for(signals, patches, 0.05);
    in.dictionary_bits = 9;
    const std::vector<int> counts = atom_count_candidates(kDefaultCount, 1);
    CHECK(learn_sized_dictionary(in, counts).stored.bits == 9);
  }
}

TEST_CASE("a candidate's cost is its error, its coefficients' bits and its blob's, at the quantizer's price",
          "[codec][dictionary_size]") {
  // Patches made of at most three analytic atoms with coefficients on the
  // quantizer's levels: atoms stored at 16 bits code them almost exactly.
  const double error = 0.01;
  const DictionarySizeInput probe = input_for(Eigen::MatrixXd::Zero(grid().samples(), 1), 1, error);
  const double step = probe.coefficient_step;
  sspc::test::CloudRng rng(15);
  Eigen::MatrixXd signals = Eigen::MatrixXd::Zero(grid().samples(), 100);
  for (Eigen::Index p = 0; p < signals.cols(); ++p)
    for (int a = 0; a < 3; ++a)
      signals.col(p) += step * static_cast<double>(1 + rng.below(20)) * analytic().col(static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(analytic().cols()))));
  const auto stored = sspc::engine::encode_dictionary(analytic(), kBins, 16);
  const double lambda = 2 * std::numbers::ln2 * step * step / 12;
  const auto small = sspc::engine::dictionary_cost(input_for(signals, 100, error), stored);
  const auto large = sspc::engine::dictionary_cost(input_for(signals, 1e6, error), stored);
  CAPTURE(small.distortion, small.coefficient_bits, small.blob_bits, small.total);
  CHECK(small.distortion < 1e-6 * signals.squaredNorm() / static_cast<double>(signals.cols()));
  CHECK(small.coefficient_bits > 0);
  CHECK(small.blob_bits == 8.0 * static_cast<double>(stored.bytes.size()));
  // The weights of docs/results.md: four times the error, lambda per bit.
  CHECK(small.total == Approx(100 * (4 * small.distortion + lambda * small.coefficient_bits) + lambda * small.blob_bits));
  CHECK(large.distortion == small.distortion);
  CHECK(large.coefficient_bits == small.coefficient_bits);
  CHECK(large.total == Approx(1e6 * (4 * large.distortion + lambda * large.coefficient_bits) + lambda * large.blob_bits));
  // R grown fourfold: the error at a 2^2.5th of that weight.
  DictionarySizeInput wide = input_for(signals, 100, error);
  wide.radius_growth = 4;
  const auto grown = sspc::engine::dictionary_cost(wide, stored);
  CHECK(grown.distortion == small.distortion);
  CHECK(grown.total == Approx(100 * (4 / std::pow(2, 2.5) * grown.distortion + lambda * grown.coefficient_bits) +
                              lambda * grown.blob_bits));
}

TEST_CASE("inconsistent training sets and counts are refused", "[codec][dictionary_size]") {
  const Eigen::MatrixXd signals = smooth_patches(20, 0.002, 16);
  const std::vector<int> counts{4, 6};
  const Eigen::MatrixXd short_rows = signals.topRows(100);
  CHECK(sspc::test::code_of([&] { learn_sized_dictionary(input_for(short_rows, 20, 0.05), counts); }) ==
        ErrorCode::InvalidArgument);
  const Eigen::MatrixXd none(grid().samples(), 0);
  CHECK(sspc::test::code_of([&] { learn_sized_dictionary(input_for(none, 20, 0.05), counts); }) ==
        ErrorCode::InvalidArgument);
  const std::vector<int> empty, descending{6, 4}, zero{0, 4};
  for (const auto* bad : {&empty, &descending, &zero})
    CHECK(sspc::test::code_of([&] { learn_sized_dictionary(input_for(signals, 20, 0.05), *bad); }) ==
          ErrorCode::InvalidArgument);
  DictionarySizeInput shrunk = input_for(signals, 20, 0.05);
  shrunk.radius_growth = 0.5;
  CHECK(sspc::test::code_of([&] { learn_sized_dictionary(shrunk, counts); }) == ErrorCode::InvalidArgument);
  const auto misfit = sspc::engine::encode_dictionary(analytic().topRows(64), 8, 7);
  CHECK(sspc::test::code_of([&] { sspc::engine::dictionary_cost(input_for(signals, 20, 0.05), misfit); }) ==
        ErrorCode::InvalidArgument);
}
