// One tile through TileEncoder and TileDecoder in memory, with the analytic
// atoms as dictionary: the decoder rebuilds exactly the seeds and frames the
// encoder used, and its points lie on the coded surface.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/patch_extractor.hpp"
#include "engine/codec/tile_coding_stages.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::engine::CodecParameters;
using sspc::engine::PointHashGrid;
using sspc::engine::PointKdTree;
using sspc::engine::TileDecoder;
using sspc::engine::TileEncoder;

// A gently curved noise-free sheet z = 0.002 (x^2 + y^2) on a jittered
// lattice of step 1 over [0, 120)^2.
std::vector<double> bowl() {
  sspc::test::CloudRng rng(111);
  std::vector<double> xyz;
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 120; ++i) {
      const double x = i + rng.uniform(-0.3, 0.3), y = j + rng.uniform(-0.3, 0.3);
      xyz.insert(xyz.end(), {x, y, 0.002 * ((x - 60) * (x - 60) + (y - 60) * (y - 60))});
    }
  return xyz;
}

struct Encoded {
  CodecParameters params;
  Eigen::MatrixXd dictionary;
  std::vector<std::uint8_t> payload;
  std::size_t surface_points = 0;  // as code_tile counts them
  std::vector<double> surface;     // as code_tile keeps them
  std::optional<std::vector<double>> direct;  // as code_tile makes them, when it does
  sspc::engine::SampledError achieved;
  std::vector<sspc::engine::SeedCell> cells;
  std::array<double, 3> origin{};
};

Encoded encode(const std::vector<double>& xyz, sspc::engine::CodecOptions options = {}) {
  Encoded e;
  const PointKdTree tree(xyz);
  options.error = 0.01;
  e.params = sspc::engine::derive_parameters(sspc::engine::estimate_spacing(tree), options);
  const sspc::engine::RadialGrid grid(e.params.bins, e.params.radius);
  const auto dict = sspc::engine::encode_dictionary(sspc::engine::analytic_atoms(grid), e.params.bins,
                                                    e.params.dictionary_bits);
  e.dictionary = dict.atoms;
  e.params.atoms = static_cast<int>(dict.atoms.cols());
  e.params.sparsity = std::min(e.params.sparsity, e.params.atoms);
  e.origin = {-0.5, -0.5, -1.0};
  const PointHashGrid points(xyz, e.params.radius);
  TileEncoder encoder(e.params, {xyz, points, {}, sspc::test::boundless_tile(e.origin)});
  const std::size_t n = encoder.select_seeds();
  encoder.build_patches(0, n);
  const sspc::engine::EncodedTile coded =
      sspc::engine::code_tile(encoder, sspc::engine::BatchOmp(e.dictionary), sspc::engine::SerialRanges{}, true);
  e.payload = coded.payload;
  e.surface_points = coded.surface_points;
  e.surface = coded.surface;
  e.direct = coded.direct;
  e.achieved = coded.achieved;
  sspc::engine::PatchExtractor extractor(xyz, points, {}, e.params, e.origin);
  e.cells = extractor.select_seeds(points.size());
  return e;
}

// The points a tile's decoder samples from its patches, in seed order.
std::vector<double> decode_surface(TileDecoder& decoder) {
  decoder.rebuild_patches(0, decoder.seed_count());
  decoder.prepare_sampling();
  std::vector<double> out;
  for (std::size_t i = 0; i < decoder.seed_count(); ++i) decoder.sample(i, out);
  return out;
}

// Every decoded point of a tile: the patches' and the direct ones.
std::vector<double> decode_all(const Encoded& e) {
  TileDecoder decoder(e.params, e.dictionary, e.payload, "tile");
  std::vector<double> out = decode_surface(decoder);
  decoder.direct_points(out);
  return out;
}

// The bowl with what no patch can follow: a thin post, a wire above it and
// scattered far points.
std::vector<double> bowl_with_clutter() {
  std::vector<double> xyz = bowl();
  sspc::test::CloudRng rng(113);
  for (int k = 0; k < 200; ++k) xyz.insert(xyz.end(), {30 + rng.uniform(-0.2, 0.2), 30 + rng.uniform(-0.2, 0.2), 0.05 * k});
  for (int k = 0; k < 300; ++k) xyz.insert(xyz.end(), {10 + 0.3 * k, 80.0, 6 + rng.uniform(-0.05, 0.05)});
  for (int k = 0; k < 30; ++k) xyz.insert(xyz.end(), {rng.uniform(0, 120), rng.uniform(0, 120), rng.uniform(20, 40)});
  return xyz;
}

}  // namespace

TEST_CASE("with an error bound every input point is within it of the decoded tile", "[codec][tile][direct]") {
  const std::vector<double> xyz = bowl_with_clutter();
  for (double bound : {0.05, 0.2, 1.0}) {
    sspc::engine::CodecOptions options;
    options.max_error = bound;
    const Encoded e = encode(xyz, options);
    REQUIRE(e.params.error_bound);
    const std::vector<double> out = decode_all(e);
    INFO("bound " << bound << ", points out " << out.size() / 3);
    CHECK(sspc::test::farthest_from(xyz, out) <= bound);
    // The encoder's own sample of the error: 1 in 64 of the points, each
    // within the bound of the surface or of its own cell.
    const std::size_t stride = sspc::engine::SampledError::kErrorSampleStride;
    CHECK(e.achieved.samples + e.achieved.far == (xyz.size() / 3 + stride - 1) / stride);
    CHECK(e.achieved.far == 0);
    CHECK(e.achieved.max <= bound);
    CHECK(e.achieved.squared_sum > 0);
  }
}

TEST_CASE("without a bound the clutter and a few isolated points are coded directly", "[codec][tile][direct]") {
  const std::vector<double> xyz = bowl_with_clutter();
  const Encoded e = encode(xyz);
  REQUIRE_FALSE(e.params.error_bound);
  const std::vector<double> out = decode_all(e);
  // Post and wire: within the direct error of the output.
  const std::vector<double> post_and_wire(xyz.begin() + 3 * 14400, xyz.end() - 3 * 30);
  CHECK(sspc::test::farthest_from(post_and_wire, out) <= e.params.direct_error);
  // 30 scattered points are too few to fake structure anywhere, so nothing
  // says they are not data: they are kept too (dense outliers are not,
  // tests/tools/bad_data_test.cpp).
  const std::vector<double> scattered(xyz.end() - 3 * 30, xyz.end());
  CHECK(sspc::test::farthest_from(scattered, out) <= e.params.direct_error);
}

TEST_CASE("the encoder keeps the points the decoder samples from the patches", "[codec][tile]") {
  // The bowl's rim patches are refused and its neighbours sampled again;
  // the clutter adds direct points, which the count leaves out.
  for (const std::vector<double>& xyz : {bowl(), bowl_with_clutter()}) {
    const Encoded e = encode(xyz);
    TileDecoder decoder(e.params, e.dictionary, e.payload, "tile");
    const std::vector<double> surface = decode_surface(decoder);
    REQUIRE(surface.size() > 0);
    CHECK(e.surface_points == surface.size() / 3);
    // Bit for bit, in the same order: attributes are coded on these.
    CHECK(e.surface == surface);
  }
}

TEST_CASE("the encoder makes the decoder's direct points where it codes cells alone", "[codec][tile][direct]") {
  // Without a bound and with bounds that code more points directly (and
  // fill points in beside them).
  std::size_t compared = 0;
  for (const std::optional<double> bound : {std::optional<double>{}, std::optional<double>{0.2}, std::optional<double>{0.05}}) {
    sspc::engine::CodecOptions options;
    options.max_error = bound;
    const Encoded e = encode(bowl_with_clutter(), options);
    TileDecoder decoder(e.params, e.dictionary, e.payload, "tile");
    INFO("bound " << bound.value_or(0) << ", direct points " << decoder.direct_point_count() << ", filled "
                  << decoder.filled_point_count());
    REQUIRE(decoder.direct_point_count() > 0);
    if (!e.direct) continue;  // sweeps: the encoder decodes them
    std::vector<double> decoded;
    decoder.direct_points(decoded);
    // Bit for bit, in the same order: attributes are coded on these.
    CHECK(*e.direct == decoded);
    ++compared;
  }
  CHECK(compared > 0);
}

TEST_CASE("the decoder rebuilds the encoder's seeds and frames exactly", "[codec][tile]") {
  const std::vector<double> xyz = bowl();
  const Encoded e = encode(xyz);
  TileDecoder decoder(e.params, e.dictionary, e.payload, "bowl tile");
  // Patches the encoder refused (rims past the bowl's edge) are left out;
  // the others come back in seed order.
  REQUIRE(decoder.seed_count() <= e.cells.size());
  REQUIRE(decoder.seed_count() > 0.8 * static_cast<double>(e.cells.size()));
  decoder.rebuild_patches(0, decoder.seed_count());
  const PointHashGrid grid(xyz, e.params.radius);
  const sspc::engine::PatchExtractor extractor(xyz, grid, {}, e.params, e.origin);
  std::size_t next = 0;
  for (std::size_t i = 0; i < decoder.seed_count(); ++i) {
    const auto& decoded = decoder.patches()[i].frame;
    const Eigen::Vector3d origin(e.origin[0], e.origin[1], e.origin[2]);
    while (next < e.cells.size() &&
           sspc::engine::seed_position(e.cells[next], e.params.seed_step, origin) != decoded.origin)
      ++next;
    INFO("seed " << i);
    REQUIRE(next < e.cells.size());
    const sspc::engine::SeedPatch built = extractor.build(e.cells[next]);
    // Bit for bit: the encoder resampled its patch in exactly this frame.
    REQUIRE((decoded.origin.array() == built.frame.origin.array()).all());
    REQUIRE((decoded.n.array() == built.frame.n.array()).all());
    REQUIRE((decoded.t1.array() == built.frame.t1.array()).all());
    REQUIRE(decoder.patches()[i].support.extent == built.samples.support.extent);
  }
}

TEST_CASE("decoded tile points lie on the coded surface", "[codec][tile]") {
  const std::vector<double> xyz = bowl();
  const Encoded e = encode(xyz);
  TileDecoder decoder(e.params, e.dictionary, e.payload, "bowl tile");
  const std::vector<double> out = decode_surface(decoder);
  const double n = static_cast<double>(out.size() / 3);
  CHECK(std::abs(n - 14400) < 0.1 * 14400);
  double worst = 0, sum_sq = 0;
  for (std::size_t i = 0; i < out.size(); i += 3) {
    const double x = out[i], y = out[i + 1];
    const double d = out[i + 2] - 0.002 * ((x - 60) * (x - 60) + (y - 60) * (y - 60));
    worst = std::max(worst, std::abs(d));
    sum_sq += d * d;
  }
  INFO("R " << e.params.radius << ", seeds " << decoder.seed_count() << ", points " << n
            << ", worst " << worst << ", rms " << std::sqrt(sum_sq / n));
  // A quadric sheet is spanned by the analytic atoms: only coefficient
  // and frame quantization remain.
  CHECK(std::sqrt(sum_sq / n) < e.params.target_error);
  CHECK(worst < 10 * e.params.target_error);
}

TEST_CASE("a dictionary of the wrong shape is refused", "[codec][tile]") {
  const Encoded e = encode(bowl());
  const Eigen::MatrixXd fewer = e.dictionary.leftCols(e.dictionary.cols() - 1);
  CHECK(sspc::test::code_of([&] {
          TileDecoder(e.params, fewer, e.payload, "t");
        }) == sspc::ErrorCode::Corrupted);
  const Eigen::MatrixXd shorter = e.dictionary.topRows(e.dictionary.rows() - 1);
  CHECK(sspc::test::code_of([&] {
          TileDecoder(e.params, shorter, e.payload, "t");
        }) == sspc::ErrorCode::Corrupted);
}

TEST_CASE("heights_from_code sums the weighted atoms and unweights them", "[codec][tile]") {
  const sspc::engine::RadialGrid grid(8, 2.0);
  const Eigen::MatrixXd atoms = sspc::engine::analytic_atoms(grid);
  sspc::engine::QuantizedCode code;
  code.atoms = {0, 3};
  code.levels = {5, -2};
  std::vector<float> heights;
  sspc::engine::heights_from_code(atoms, grid, code, 0.1, heights);
  REQUIRE(heights.size() == 64);
  for (int s = 0; s < 64; ++s) {
    const double expected = (0.5 * atoms(s, 0) - 0.2 * atoms(s, 3)) / grid.weight(s);
    REQUIRE(heights[s] == Approx(expected).margin(1e-6));
  }
}

// A payload picks each seed's lattice spacing, down to R / 256 (about 2.6e5
// lattice points per seed); enough such seeds would ask for more than the
// 2^32 points a tile may hold, and the decoder refuses them before sampling.
TEST_CASE("a payload asking for more points than a tile may hold is refused", "[codec][tile]") {
  const CodecParameters p = sspc::test::test_parameters();
  sspc::test::CloudRng rng(112);
  auto records = sspc::test::random_records(17000, p, rng);
  for (auto& r : records) {
    r.empty = false;
    r.density_level = sspc::engine::kMinDensityLevel;
  }
  const auto payload = sspc::test::tile_payload(sspc::engine::encode_tile_streams(sspc::engine::TileContent::of(records), p).payload, p);
  const sspc::engine::RadialGrid grid(p.bins, p.radius);
  Eigen::MatrixXd dictionary = Eigen::MatrixXd::Zero(grid.samples(), p.atoms);
  dictionary.topRows(1).setOnes();
  CHECK(sspc::test::code_of([&] {
          TileDecoder decoder(p, dictionary, payload, "dense tile");
        }) == sspc::ErrorCode::LimitExceeded);
  // 4000 of them stay within the limit.
  records.resize(4000);
  const auto fewer = sspc::test::tile_payload(sspc::engine::encode_tile_streams(sspc::engine::TileContent::of(records), p).payload, p);
  CHECK_NOTHROW(TileDecoder(p, dictionary, fewer, "dense tile"));
}

TEST_CASE("the surface resampled after refusals is the full rebuild's, to the bit", "[codec][tile]") {
  // Two sheets 0.4 apart over a third of the bowl: patches spanning both
  // average them and are refused, and their neighbours sample again.
  std::vector<double> xyz = bowl();
  sspc::test::CloudRng rng(117);
  for (std::size_t p = 0; p < xyz.size(); p += 3)
    if (xyz[p] < 40 && rng.coin(0.5)) xyz[p + 2] += 0.4;
  const PointKdTree tree(xyz);
  sspc::engine::CodecOptions options;
  options.error = 0.01;
  CodecParameters params = sspc::engine::derive_parameters(sspc::engine::estimate_spacing(tree), options);
  const sspc::engine::RadialGrid grid(params.bins, params.radius);
  const auto dict = sspc::engine::encode_dictionary(sspc::engine::analytic_atoms(grid), params.bins,
                                                    params.dictionary_bits);
  params.atoms = static_cast<int>(dict.atoms.cols());
  params.sparsity = std::min(params.sparsity, params.atoms);
  const PointHashGrid points(xyz, params.radius);
  TileEncoder encoder(params, {xyz, points, {}, sspc::test::boundless_tile({-0.5, -0.5, -1.0})});
  const std::size_t n = encoder.select_seeds();
  encoder.build_patches(0, n);
  const sspc::engine::BatchOmp omp(dict.atoms);
  encoder.code_patches(omp, 0, n);
  encoder.start_reconstruction(dict.atoms);
  encoder.rebuild_patches(0, n);
  encoder.prepare_sampling();
  std::vector<std::vector<double>> unrefused(n);
  for (std::size_t i = 0; i < n; ++i) encoder.sample_surface(i, unrefused[i]);
  const std::vector<sspc::engine::stages::SurfacePart> parts =
      sspc::engine::stages::surface(encoder, sspc::engine::SerialRanges{});
  REQUIRE(encoder.any_refused());
  // The full rebuild: every seed sampled whole with the refusals in place.
  std::vector<double> full;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t first = full.size();
    encoder.sample_surface(i, full);
    changed += !std::equal(full.begin() + static_cast<std::ptrdiff_t>(first), full.end(), unrefused[i].begin(),
                           unrefused[i].end());
  }
  // Refused seeds and neighbours that took over their points.
  CHECK(changed > 10);
  REQUIRE(parts.size() == 1);
  REQUIRE(parts[0].xyz == full);  // bitwise: the same doubles in the same order
}
