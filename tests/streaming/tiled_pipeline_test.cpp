// The out-of-core pipeline end to end on a cloud cut into many tiles: each
// tile decodes alone to exactly its share of the full decode, box queries
// give exactly the crop of the full decode, tiles neither overlap nor leave
// seams, the bytes do not depend on the thread count, and no temporary file
// outlives a run, whether it succeeds or fails.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_precision.hpp"
#include "engine/codec/dictionary_size.hpp"
#include "engine/metrics/cloud_metrics.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::streaming::CompressionReport;
using sspc::streaming::CompressOptions;
using sspc::streaming::DecompressOptions;
using sspc::streaming::QueryBox;

constexpr double kSigma = 0.1;

struct TiledFixture {
  sspc::test::ScratchDir dir{"tiled"};
  sspc::test::NoisyCloud cloud = sspc::test::make_relief(200, kSigma, 301);
  std::string input = dir.file("in.ply");
  std::string temp = dir.file("tmp");

  TiledFixture() {
    sspc::test::write_ply(input, cloud.noisy);
    std::filesystem::create_directory(temp);
  }

  // The input coded at its noise into dir/out, buckets in temp.
  CompressOptions options(const std::string& out) const {
    CompressOptions o;
    o.inputs = {input};
    o.output = dir.file(out);
    o.temp_dir = temp;
    o.codec.error = kSigma;
    return o;
  }

  CompressionReport compress(const std::string& out, std::uint64_t tile_points, int threads = 2) const {
    CompressOptions o = options(out);
    o.threads = threads;
    o.tile_points = tile_points;
    return sspc::streaming::compress_file(o);
  }

  std::vector<double> decode(const std::string& in, DecompressOptions o = {}) const {
    o.input = dir.file(in);
    o.output = dir.file("decoded.ply");
    std::filesystem::remove(o.output);
    sspc::streaming::decompress_file(o);
    return sspc::test::read_ply_points(o.output);
  }

  bool temp_is_empty() const { return std::filesystem::is_empty(temp); }
};

bool inside(const QueryBox& q, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < q.min[a] || p[a] > q.max[a]) return false;
  return true;
}

}  // namespace

TEST_CASE("every tile decodes alone to exactly its share of the full decode", "[streaming][tiled]") {
  const TiledFixture f;
  const CompressionReport r = f.compress("tiled.sspc", 6000);
  REQUIRE(r.tiles >= 8);
  const std::vector<double> full = f.decode("tiled.sspc");
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("tiled.sspc"));
  REQUIRE(reader.tile_count() == r.tiles);
  std::vector<double> joined;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    DecompressOptions o;
    o.tiles = std::vector<std::size_t>{t};
    const std::vector<double> part = f.decode("tiled.sspc", o);
    const auto& e = reader.tile(t);
    for (std::size_t p = 0; p < part.size(); p += 3)
      for (int a = 0; a < 3; ++a) {
        REQUIRE(part[p + a] >= e.bbox_min[a]);
        REQUIRE(part[p + a] < e.bbox_max[a]);
      }
    joined.insert(joined.end(), part.begin(), part.end());
  }
  CHECK(joined == full);
  CHECK(f.temp_is_empty());
}

TEST_CASE("tile regions are disjoint", "[streaming][tiled]") {
  const TiledFixture f;
  f.compress("tiled.sspc", 6000);
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("tiled.sspc"));
  for (std::size_t i = 0; i < reader.tile_count(); ++i)
    for (std::size_t j = i + 1; j < reader.tile_count(); ++j) {
      const auto& a = reader.tile(i);
      const auto& b = reader.tile(j);
      bool overlap = true;
      for (int k = 0; k < 3; ++k)
        overlap = overlap && a.bbox_min[k] < b.bbox_max[k] && b.bbox_min[k] < a.bbox_max[k];
      INFO("tiles " << i << " and " << j);
      CHECK_FALSE(overlap);
    }
}

TEST_CASE("a box query gives exactly the crop of the full decode", "[streaming][tiled]") {
  const TiledFixture f;
  f.compress("tiled.sspc", 6000);
  const std::vector<double> full = f.decode("tiled.sspc");
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("tiled.sspc"));
  // Across a tile corner, so several tiles contribute.
  const auto& e = reader.tile(0);
  QueryBox q;
  for (int a = 0; a < 2; ++a) {
    q.min[a] = e.bbox_max[a] - 20;
    q.max[a] = e.bbox_max[a] + 15;
  }
  q.min[2] = -1e9;
  q.max[2] = 1e9;
  DecompressOptions o;
  o.box = q;
  const std::vector<double> got = f.decode("tiled.sspc", o);
  std::vector<double> crop;
  for (std::size_t p = 0; p < full.size(); p += 3)
    if (inside(q, &full[p])) crop.insert(crop.end(), &full[p], &full[p] + 3);
  REQUIRE(crop.size() > 300);
  CHECK(got == crop);
}

TEST_CASE("tiled output is the same for one and two threads", "[streaming][tiled]") {
  const TiledFixture f;
  f.compress("one.sspc", 6000, 1);
  f.compress("two.sspc", 6000, 2);
  CHECK(sspc::test::same_file_bytes(f.dir.file("one.sspc"), f.dir.file("two.sspc")));
}

TEST_CASE("tiling costs little accuracy and rate and leaves no seams", "[streaming][tiled]") {
  const TiledFixture f;
  const CompressionReport whole = f.compress("whole.sspc", 1'000'000);
  const CompressionReport tiled = f.compress("tiled.sspc", 6000);
  REQUIRE(whole.tiles == 1);
  REQUIRE(tiled.tiles >= 8);
  const auto m_whole = sspc::engine::compare_clouds(f.cloud.noisy, f.decode("whole.sspc"));
  const auto m_tiled = sspc::engine::compare_clouds(f.cloud.noisy, f.decode("tiled.sspc"));
  INFO("bytes " << whole.bytes << " -> " << tiled.bytes << ", D2 " << m_whole.d2_rmse << " -> "
                << m_tiled.d2_rmse << ", share " << m_whole.share_d1_above_threshold << " -> "
                << m_tiled.share_d1_above_threshold << ", points " << m_whole.points_test << " -> "
                << m_tiled.points_test);
  // Each file is one draw of seeds and dictionary, now a function of the
  // point set: on synthetic reliefs of 40 K points the tiled file's D2 over
  // the whole file's spans 0.99-1.02 over four orders of one cloud (before
  // the order was canonical) and averages 1.00 over six clouds; this cloud
  // draws 1.055 (docs/results.md, "Many files against the order").
  CHECK(m_tiled.d2_rmse <= 1.07 * m_whole.d2_rmse);
  // A gap or a doubled layer at the borders would show in the point count
  // and in the share of input points far from the output.
  CHECK(std::abs(double(m_tiled.points_test) - double(m_whole.points_test)) <= 0.03 * m_whole.points_test);
  CHECK(m_tiled.share_d1_above_threshold <= m_whole.share_d1_above_threshold + 0.01);
  CHECK(m_tiled.hausdorff_trimmed <= 1.5 * m_whole.hausdorff_trimmed);
}

TEST_CASE("a failure after bucketing leaves no temporary file and no output", "[streaming][tiled]") {
  const TiledFixture f;
  CompressOptions o;
  o.inputs = {f.input};
  o.output = f.dir.file("missing-dir/out.sspc");  // fails when the container is opened
  o.temp_dir = f.temp;
  o.tile_points = 6000;
  CHECK_THROWS_AS(sspc::streaming::compress_file(o), sspc::Error);
  CHECK(f.temp_is_empty());
  CHECK_FALSE(std::filesystem::exists(f.dir.file("missing-dir")));
}

TEST_CASE("a dictionary smaller than the analytic atoms starts from its share of them", "[streaming][tiled]") {
  const TiledFixture f;
  for (const int atoms : {1, 4}) {
    CompressOptions o = f.options("small-dictionary.sspc");
    std::filesystem::remove(o.output);
    o.codec.atoms = atoms;
    o.codec.sparsity = 1;
    const CompressionReport r = sspc::streaming::compress_file(o);
    CHECK(r.params.atoms == atoms);
    CHECK(r.seeds > 0);
    const std::vector<double> decoded = f.decode("small-dictionary.sspc");
    const auto m = sspc::engine::compare_clouds(f.cloud.noisy, decoded);
    // Flat or tilted patches miss the relief's bumps; the direct layer
    // codes what they miss beyond the direct coding distance.
    CAPTURE(atoms, m.d2_rmse);
    CHECK(m.d2_rmse <= r.params.direct_error);
  }
}

// A one-tile file is prepared for the dictionary pass and coded from that
// state; the dictionary's size, which the patches it holds decide, is only
// known after. Its coefficients must still be coded for that size.
TEST_CASE("a single tile whose dictionary grows past the default size decodes", "[streaming][tiled]") {
  sspc::test::ScratchDir dir("grown-dictionary");
  sspc::test::write_ply(dir.file("in.ply"), sspc::test::make_relief(390, 0.05, 31).noisy);
  CompressOptions o;
  o.inputs = {dir.file("in.ply")};
  o.output = dir.file("out.sspc");
  o.codec.radius = 2.4;  // about 13,000 patches: 13 or more atoms
  const CompressionReport r = sspc::streaming::compress_file(o);
  REQUIRE(r.tiles == 1);
  REQUIRE(r.params.atoms > sspc::engine::kDefaultAtoms);
  sspc::streaming::DecompressOptions d;
  d.input = o.output;
  d.output = dir.file("decoded.ply");
  REQUIRE_NOTHROW(sspc::streaming::decompress_file(d));
  CHECK(sspc::test::read_ply_points(d.output).size() > 3 * 100000);
}

TEST_CASE("queries name what is wrong with them", "[streaming][tiled]") {
  const TiledFixture f;
  f.compress("tiled.sspc", 6000);
  DecompressOptions o;
  o.tiles = std::vector<std::size_t>{9999};
  CHECK(sspc::test::code_of([&] { f.decode("tiled.sspc", o); }) == sspc::ErrorCode::InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(f.dir.file("decoded.ply")));
}

namespace {

// Points within `width` of an x or y edge that one tile region shares with
// another (the outer sides of the layout are not borders).
std::vector<double> border_strip(const std::vector<double>& xyz, const sspc::io::ContainerReader& reader,
                                 double width) {
  std::vector<double> edges[2];
  for (std::size_t t = 0; t < reader.tile_count(); ++t)
    for (int a = 0; a < 2; ++a) {
      const double lo = reader.tile(t).bbox_min[a];
      if (lo > reader.header().bbox_min[a]) edges[a].push_back(lo);
    }
  std::vector<double> strip;
  for (std::size_t p = 0; p < xyz.size(); p += 3) {
    bool near = false;
    for (int a = 0; a < 2 && !near; ++a)
      for (double e : edges[a]) near = near || std::abs(xyz[p + a] - e) < width;
    if (near) strip.insert(strip.end(), &xyz[p], &xyz[p] + 3);
  }
  return strip;
}

}  // namespace

TEST_CASE("tile borders have no gap, doubled layer or seam", "[streaming][tiled]") {
  const TiledFixture f;
  REQUIRE(f.compress("whole.sspc", 1'000'000).tiles == 1);
  const CompressionReport tiled = f.compress("tiled.sspc", 6000);
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("tiled.sspc"));
  const double width = tiled.params.radius / 2;
  const auto ref = border_strip(f.cloud.noisy, reader, width);
  const auto out_whole = border_strip(f.decode("whole.sspc"), reader, width);
  const auto out_tiled = border_strip(f.decode("tiled.sspc"), reader, width);
  REQUIRE(ref.size() / 3 > 2000);
  INFO("points near borders: input " << ref.size() / 3 << ", untiled " << out_whole.size() / 3
                                     << ", tiled " << out_tiled.size() / 3);
  // A doubled layer or a gap would change the count by far more.
  CHECK(std::abs(double(out_tiled.size()) - double(out_whole.size())) <= 0.05 * out_whole.size());
  const auto m_whole = sspc::engine::compare_clouds(ref, out_whole);
  const auto m_tiled = sspc::engine::compare_clouds(ref, out_tiled);
  INFO("D2 near borders: untiled " << m_whole.d2_rmse << ", tiled " << m_tiled.d2_rmse);
  CHECK(m_tiled.d2_rmse <= 1.1 * m_whole.d2_rmse);
  CHECK(m_tiled.ref_to_test.hausdorff_trimmed <= 1.5 * m_whole.ref_to_test.hausdorff_trimmed);
}

// The stored atoms' precision is the dictionary pass's choice unless given;
// the decoder reads it from the parameters either way.
TEST_CASE("the dictionary's precision is chosen unless given, and the file decodes either way",
          "[streaming][tiled]") {
  const TiledFixture f;
  for (const std::optional<int> bits : {std::optional<int>{}, std::optional<int>{5}}) {
    CompressOptions o = f.options("precision.sspc");
    std::filesystem::remove(o.output);
    o.codec.dictionary_bits = bits;
    const CompressionReport r = sspc::streaming::compress_file(o);
    CAPTURE(bits.value_or(0), r.params.dictionary_bits);
    if (bits)
      CHECK(r.params.dictionary_bits == *bits);
    else
      CHECK((r.params.dictionary_bits >= sspc::engine::kFewestDictionaryBits &&
             r.params.dictionary_bits <= sspc::engine::kMostDictionaryBits));
    const auto reader = sspc::io::ContainerReader::open_file(o.output);
    const auto stored = reader.parameters();
    CHECK(sspc::engine::parse_parameters({stored.begin(), stored.end()}).dictionary_bits == r.params.dictionary_bits);
    const auto m = sspc::engine::compare_clouds(f.cloud.noisy, f.decode("precision.sspc"));
    CAPTURE(m.d2_rmse);
    CHECK(m.d2_rmse <= r.params.direct_error);
  }
}

// The atom count is the dictionary pass's choice unless given: a given
// count is stored whatever the error; otherwise the default's at the
// noise, where R is the density's, and one of the counts tried, fewer, at
// a large error.
TEST_CASE("the atom count is chosen unless given, and the file decodes either way", "[streaming][tiled]") {
  const TiledFixture f;
  std::vector<int> chosen;
  for (const double error : {kSigma, 32 * kSigma})
    for (const std::optional<int> atoms : {std::optional<int>{}, std::optional<int>{10}}) {
      CompressOptions o = f.options("atoms.sspc");
      std::filesystem::remove(o.output);
      o.codec.error = error;
      o.codec.atoms = atoms;
      const CompressionReport r = sspc::streaming::compress_file(o);
      CAPTURE(error, atoms.value_or(0), r.params.atoms);
      const std::vector<int> tried = sspc::engine::atom_count_candidates(sspc::engine::kDefaultAtoms, 1);
      if (atoms)
        CHECK(r.params.atoms == *atoms);
      else {
        CHECK(std::find(tried.begin(), tried.end(), r.params.atoms) != tried.end());
        chosen.push_back(r.params.atoms);
      }
      const auto reader = sspc::io::ContainerReader::open_file(o.output);
      const auto stored = reader.parameters();
      CHECK(sspc::engine::parse_parameters({stored.begin(), stored.end()}).atoms == r.params.atoms);
      const auto m = sspc::engine::compare_clouds(f.cloud.noisy, f.decode("atoms.sspc"));
      CAPTURE(m.d2_rmse);
      CHECK(m.d2_rmse <= r.params.direct_error);
    }
  CAPTURE(chosen);
  REQUIRE(chosen.size() == 2);
  CHECK(chosen[0] == sspc::engine::kDefaultAtoms);
  CHECK(chosen[1] < chosen[0]);
}
