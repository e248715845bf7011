// --max-error through the tiled pipeline: every input point, the ones no
// patch can follow included, comes back within the bound of the decoded
// cloud, whichever tile owns it and however many threads code it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

// A noisy relief with clutter: thin posts, a wire and scattered far points.
std::vector<double> cluttered_relief() {
  std::vector<double> xyz = sspc::test::make_relief(150, 0.05, 401).noisy;
  sspc::test::CloudRng rng(402);
  for (int post = 0; post < 6; ++post) {
    const double x = 10 + 22 * post, y = 20 + 18 * post;
    for (int k = 0; k < 120; ++k) xyz.insert(xyz.end(), {x + rng.uniform(-0.1, 0.1), y + rng.uniform(-0.1, 0.1), 0.1 * k});
  }
  for (int k = 0; k < 400; ++k) xyz.insert(xyz.end(), {5 + 0.35 * k, 75.0, 9 + rng.uniform(-0.02, 0.02)});
  for (int k = 0; k < 50; ++k) xyz.insert(xyz.end(), {rng.uniform(0, 150), rng.uniform(0, 150), rng.uniform(20, 60)});
  return xyz;
}

struct DefaultRun {
  double direct_error = 0;
  std::vector<double> decoded;
};

// Compresses `input` through the tiled pipeline without an error bound and
// decodes it.
DefaultRun default_round_trip(const std::vector<double>& input, sspc::streaming::CompressOptions o,
                              const sspc::test::ScratchDir& dir) {
  sspc::test::write_ply(dir.file("in.ply"), input);
  o.inputs = {dir.file("in.ply")};
  o.output = dir.file("out.sspc");
  const auto report = sspc::streaming::compress_file(o);
  REQUIRE_FALSE(report.params.error_bound);
  sspc::streaming::DecompressOptions d;
  d.input = o.output;
  d.output = dir.file("decoded.ply");
  sspc::streaming::decompress_file(d);
  return {report.params.direct_error, sspc::test::read_ply_points(d.output)};
}

struct BoundedRun {
  sspc::streaming::CompressionReport report;
  std::vector<std::uint8_t> bytes;  // of out.sspc
  std::vector<double> decoded;
};

// Compresses dir's in.ply with --max-error `bound` into tiles of
// `tile_points` on `threads` threads, into out.sspc, and decodes it.
BoundedRun bounded_round_trip(const sspc::test::ScratchDir& dir, double bound, std::uint64_t tile_points, int threads) {
  sspc::streaming::CompressOptions o;
  o.inputs = {dir.file("in.ply")};
  o.output = dir.file("out.sspc");
  std::filesystem::remove(o.output);
  o.threads = threads;
  o.tile_points = tile_points;
  o.codec.max_error = bound;
  BoundedRun run;
  run.report = sspc::streaming::compress_file(o);
  run.bytes = sspc::test::file_bytes(o.output);
  sspc::streaming::DecompressOptions d;
  d.input = o.output;
  d.output = dir.file("decoded.ply");
  std::filesystem::remove(d.output);
  sspc::streaming::decompress_file(d);
  run.decoded = sspc::test::read_ply_points(d.output);
  return run;
}

}  // namespace

TEST_CASE("with --max-error every input point is within the bound of the output", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("error-bound");
  const std::vector<double> input = cluttered_relief();
  sspc::test::write_ply(dir.file("in.ply"), input);
  for (double bound : {0.08, 0.5}) {
    std::vector<std::uint8_t> first;
    for (int threads : {1, 2}) {
      const BoundedRun run = bounded_round_trip(dir, bound, 6000, threads);
      const auto& report = run.report;
      INFO("bound " << bound << ", threads " << threads << ", tiles " << report.tiles << ", direct "
                    << report.direct_points);
      REQUIRE(report.tiles >= 4);
      CHECK(report.direct_points > 0);
      if (first.empty()) first = run.bytes;
      CHECK(run.bytes == first);

      const auto check = sspc::streaming::check_container(dir.file("out.sspc"));
      CHECK(check.passed());
      CHECK(check.error_bound == bound);
      CHECK(check.direct_points == report.direct_points);
      CHECK(sspc::test::farthest_from(input, run.decoded) <= bound);
    }
  }
}

// A spinning sensor's frame at scanner precision: its direct points go as
// sweeps (in several tiles, in the one holding the sensor), and the bound
// holds on the float output.
TEST_CASE("a spinning sensor's frame is swept and keeps the bound", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("error-bound-sweep");
  const std::vector<double> input = sspc::test::ring_scan(32, 1200, 0.02, 405);
  sspc::test::write_ply(dir.file("in.ply"), input);
  const double bound = 0.02;
  for (std::uint64_t tile_points : {std::uint64_t{1} << 20, std::uint64_t{10000}}) {
    std::vector<std::uint8_t> first;
    for (int threads : {1, 2}) {
      const BoundedRun run = bounded_round_trip(dir, bound, tile_points, threads);
      const auto& report = run.report;
      INFO("tile points " << tile_points << ", threads " << threads << ", tiles " << report.tiles);
      CHECK(report.tiles >= (tile_points < 20000 ? 4u : 1u));
      CHECK(report.swept_points > (tile_points < 20000 ? report.direct_points / 10 : report.direct_points / 2));
      if (first.empty()) first = run.bytes;
      CHECK(run.bytes == first);
      CHECK(sspc::streaming::check_container(dir.file("out.sspc")).passed());
      CHECK(sspc::test::farthest_from(input, run.decoded) <= bound);
    }
  }
}

TEST_CASE("without a bound the direct layer keeps the clutter and a few isolated points", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("direct-default");
  const std::vector<double> input = cluttered_relief();
  sspc::streaming::CompressOptions o;
  o.tile_points = 6000;
  const DefaultRun run = default_round_trip(input, o, dir);
  const std::size_t scattered = 3 * 50;
  const std::vector<double> clutter(input.end() - 3 * (6 * 120 + 400) - scattered, input.end() - scattered);
  CHECK(sspc::test::farthest_from(clutter, run.decoded) <= run.direct_error);
  // 50 points scattered over the scene are too few to be told from data.
  const std::vector<double> far(input.end() - scattered, input.end());
  CHECK(sspc::test::farthest_from(far, run.decoded) <= run.direct_error);
}

// Two scan lines 0.8 R apart, a point every 0.45 R, far above the relief:
// too sparse for a patch, and their six nearest lie on a plane, not a line,
// as on a spinning LiDAR's far rings. With nothing scattered about, every
// point the patches miss is kept, these lines too.
TEST_CASE("without a bound sparse pairs of scan lines are kept", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("direct-lines");
  constexpr double kRadius = 6;
  std::vector<double> input = sspc::test::make_relief(150, 0.05, 403).noisy;
  const std::size_t relief_values = input.size();
  sspc::test::CloudRng rng(404);
  for (double z : {30.0, 40.0, 50.0})
    for (double y : {70.0, 70.0 + 0.8 * kRadius})
      for (double x = 5; x < 145; x += 0.45 * kRadius)
        input.insert(input.end(), {x + rng.uniform(-0.01, 0.01), y + rng.uniform(-0.01, 0.01), z});
  sspc::streaming::CompressOptions o;
  o.codec.radius = kRadius;
  const DefaultRun run = default_round_trip(input, o, dir);
  const std::vector<double> lines(input.begin() + static_cast<std::ptrdiff_t>(relief_values), input.end());
  CHECK(sspc::test::farthest_from(lines, run.decoded) <= run.direct_error);
}

// A range scan at scanner precision: rows of a relief in the scanner's
// order, with its steady steps. Under a fine bound nearly every point goes
// directly, and its cells go in that order (direct form 5), smaller than
// the same points shuffled, which the lattice codes; the bound holds
// either way, and the bytes are the same on any thread count.
TEST_CASE("with a fine --max-error a range scan's direct cells follow its order", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("error-bound-scan");
  std::vector<double> scan;
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 120; ++i) {
      const double x = 1.03 * i + 0.2 * std::sin(0.05 * j), y = 0.97 * j + 0.1 * std::sin(0.07 * i);
      scan.insert(scan.end(), {x, y, sspc::test::relief_height(x, y)});
    }
  std::vector<double> shuffled = scan;
  sspc::test::CloudRng rng(406);
  for (std::size_t i = shuffled.size() / 3 - 1; i > 0; --i) {
    const std::size_t k = rng.below(i + 1);
    for (int a = 0; a < 3; ++a) std::swap(shuffled[3 * i + a], shuffled[3 * k + a]);
  }
  const double bound = 0.01;
  std::vector<std::size_t> sizes;
  for (const std::vector<double>* input : {&scan, &shuffled}) {
    sspc::test::write_ply(dir.file("in.ply"), *input);
    std::vector<std::uint8_t> first;
    for (int threads : {1, 2}) {
      const BoundedRun run = bounded_round_trip(dir, bound, 1u << 20, threads);
      INFO("shuffled " << (input == &shuffled) << ", threads " << threads);
      CHECK(run.report.direct_points > input->size() / 3 / 2);
      if (first.empty()) first = run.bytes;
      CHECK(run.bytes == first);
      CHECK(sspc::streaming::check_container(dir.file("out.sspc")).passed());
      CHECK(sspc::test::farthest_from(*input, run.decoded) <= bound);
    }
    sizes.push_back(first.size());
  }
  CHECK(10 * sizes[0] < 9 * sizes[1]);
}

// Under a bound far below the noise every point goes directly and no tile
// codes a patch: a file of one tile then carries one zero atom, not the
// dictionary learnt before coding, which no tile would read. Under a loose
// bound the patches use the learnt one.
TEST_CASE("a one-tile file whose tile codes no patch carries no learnt dictionary", "[streaming][error_bound]") {
  sspc::test::ScratchDir dir("error-bound-no-patches");
  const std::vector<double> input = sspc::test::make_relief(150, 0.05, 407).noisy;
  sspc::test::write_ply(dir.file("in.ply"), input);
  std::vector<std::uint64_t> seeds;
  for (double bound : {0.005, 0.5}) {
    const BoundedRun run = bounded_round_trip(dir, bound, 1u << 20, 1);
    INFO("bound " << bound << ", seeds " << run.report.seeds);
    REQUIRE(run.report.tiles == 1);
    seeds.push_back(run.report.seeds);
    const auto reader = sspc::io::ContainerReader::open_file(dir.file("out.sspc"));
    const auto stored = reader.parameters();
    const int atoms = sspc::engine::parse_parameters({stored.begin(), stored.end()}).atoms;
    CHECK(atoms == run.report.params.atoms);
    CHECK(reader.dictionary().size() == run.report.dictionary_bytes);
    if (run.report.seeds == 0) {
      CHECK(atoms == 1);
      CHECK(reader.dictionary().size() < 16);
    } else {
      CHECK(atoms > 1);
      CHECK(reader.dictionary().size() > 100);
    }
    CHECK(sspc::streaming::check_container(dir.file("out.sspc")).passed());
    CHECK(sspc::test::farthest_from(input, run.decoded) <= bound);
  }
  REQUIRE(seeds.size() == 2);
  CHECK(seeds[0] == 0);
  CHECK(seeds[1] > 0);
}
