#pragma once
// Shared by the tile-decoder fuzz target and the corpus replay test.
// Arbitrary bytes as the payload of one tile of a fixed, valid container:
// the parameters and dictionary of a small generated sheet, built once in
// memory. Decoding the streams, rebuilding the patches, preparing the
// sampler and sampling every seed either succeed, with finite points, or
// throw sspc::Error.
//
// The decoder honours any density a payload declares, and a few bytes can
// ask for billions of lattice points; inputs whose sampling would exceed a
// fixed budget are decoded but not sampled, so each run stays short.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_coding_stages.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"

namespace sspc::fuzz {

constexpr std::uint64_t kMaxFuzzSeeds = 4096;
constexpr double kMaxLatticePoints = 1 << 18;
// Lattice points times the seeds each may be checked against.
constexpr double kMaxSamplingWork = 1 << 25;

struct Container {
  sspc::engine::CodecParameters params;
  Eigen::MatrixXd dictionary;
  std::array<double, 3> origin{};
  std::vector<std::uint8_t> payload;  // the sheet's own tile
};

// A wavy sheet of 40 x 40 points on a unit lattice, with a fixed
// xorshift jitter so the tile has varied frames and codes.
inline std::vector<double> sheet() {
  std::vector<double> xyz;
  std::uint64_t state = 0x2545F4914F6CDD1Dull;
  auto jitter = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  };
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const double x = i + 0.6 * jitter(), y = j + 0.6 * jitter();
      xyz.insert(xyz.end(), {x, y, 1.5 * std::sin(x / 6) * std::cos(y / 7) + 0.05 * jitter()});
    }
  // A post standing on it: points no patch fits, so the payload has a
  // direct layer too.
  for (int k = 0; k < 60; ++k) xyz.insert(xyz.end(), {20 + 0.1 * jitter(), 20 + 0.1 * jitter(), 2.0 + 0.1 * k});
  return xyz;
}

inline Container build_container() {
  Container c;
  const std::vector<double> xyz = sheet();
  const sspc::engine::PointKdTree tree(xyz);
  sspc::engine::CodecOptions options;
  options.error = 0.02;
  c.params = sspc::engine::derive_parameters(sspc::engine::estimate_spacing(tree), options);
  // Pinned rather than the codec's current defaults, so that the corpus
  // payloads stay valid when defaults change (and the angle path is covered).
  c.params.normal_bits = 4;
  c.params.angle_bits = 3;
  c.params.direct_point_fill = false;  // the corpus's payload heads have no filled count
  c.params.seed_cells_by_lattice = false;  // nor "SPP7" seeds (decode_and_sample reads both)
  c.params.dictionary_fits = false;        // nor "SPP8" atoms: the dictionary below is planar
  const sspc::engine::RadialGrid grid(c.params.bins, c.params.radius);
  const auto encoded = sspc::engine::encode_dictionary(sspc::engine::analytic_atoms(grid), c.params.bins,
                                                       c.params.dictionary_bits);
  c.params.atoms = static_cast<int>(encoded.atoms.cols());
  c.params.sparsity = std::min(c.params.sparsity, c.params.atoms);
  // What a decompressor would hold: the parameters and atoms read back.
  c.params = sspc::engine::parse_parameters(sspc::engine::serialize_parameters(c.params));
  c.dictionary = sspc::engine::decode_dictionary(encoded.bytes, c.params.bins, c.params.dictionary_bits,
                                                 c.params.atoms);
  c.origin = {-1.0, -1.0, -2.0};
  constexpr double kFar = 1e300;
  const sspc::engine::TileHeader header{c.origin, {-kFar, -kFar, -kFar}, {kFar, kFar, kFar}};
  const sspc::engine::PointHashGrid points(xyz, c.params.radius);
  sspc::engine::TileEncoder encoder(c.params, {xyz, points, {}, header});
  const std::size_t seeds = encoder.select_seeds();
  encoder.build_patches(0, seeds);
  c.payload = sspc::engine::code_tile(encoder, sspc::engine::BatchOmp(c.dictionary),
                                      sspc::engine::SerialRanges{}).payload;
  return c;
}

inline const Container& container() {
  static const Container c = [] {
    Container built = build_container();
    // The sheet's own tile must decode, or the harness itself is broken.
    sspc::engine::TileDecoder check(built.params, built.dictionary, built.payload, "sheet");
    if (check.seed_count() == 0) throw std::logic_error("the sheet tile decodes to no seeds");
    if (check.direct_point_count() == 0) throw std::logic_error("the sheet tile has no direct points");
    return built;
  }();
  return c;
}

// Lattice points the sampler would visit for these records.
inline double lattice_points(const std::vector<sspc::engine::SeedRecord>& records) {
  double total = 0;
  for (const auto& r : records) {
    if (r.empty) continue;
    const double m = std::floor(std::exp2(-static_cast<double>(r.density_level) /
                                          sspc::engine::kDensitySteps));
    total += (2 * m + 1) * (2 * m + 1);
  }
  return total;
}

// Throws sspc::Error for a refused payload, std::logic_error for a broken
// invariant (which the fuzzer turns into a crash). seed_cells_by_lattice:
// the seeds stream read as parameters "SPP7" have it, the lattice point
// coder's, rather than as the container's Morton gaps.
inline void decode_and_sample(std::span<const std::uint8_t> payload, bool seed_cells_by_lattice = false) {
  const Container& c = container();
  sspc::engine::CodecParameters params = c.params;
  params.seed_cells_by_lattice = seed_cells_by_lattice;
  const auto streams = sspc::engine::tile_streams_part(payload, sspc::engine::tile_header_layout(params), "fuzz");
  sspc::engine::ByteReader head(streams, "fuzz");
  if (head.read_varint() > kMaxFuzzSeeds) return;
  const auto content = sspc::engine::decode_tile_streams(streams, params, "fuzz");
  const auto& records = content.records;
  sspc::engine::TileDecoder decoder(params, c.dictionary, payload, "fuzz");
  if (decoder.seed_count() != records.size()) throw std::logic_error("seed counts disagree");
  if (decoder.direct_point_count() != content.direct_count()) throw std::logic_error("direct counts disagree");
  const std::size_t n = decoder.seed_count();
  // Two ranges, as parallel callers split them.
  decoder.rebuild_patches(0, n / 2);
  decoder.rebuild_patches(n / 2, n);
  const double lattice = lattice_points(records);
  if (lattice > kMaxLatticePoints || lattice * static_cast<double>(n + 1) > kMaxSamplingWork) return;
  decoder.prepare_sampling();
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) decoder.sample(i, xyz);
  decoder.direct_points(xyz);
  for (std::size_t p = 0; p < xyz.size(); p += 3)
    if (!decoder.header().contains(&xyz[p])) throw std::logic_error("a decoded point is outside the region");
  if (xyz.size() % 3 != 0) throw std::logic_error("points are not triples");
  for (double v : xyz)
    if (!std::isfinite(v)) throw std::logic_error("a decoded coordinate is not finite");
}

}  // namespace sspc::fuzz
