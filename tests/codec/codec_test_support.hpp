#pragma once
// Shared by the codec tests: scratch directories, PLY files of generated
// clouds, random seed records, and assertions on sspc::Error codes.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/patch_extractor.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "error/error.hpp"
#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"
#include "tests/error_test_support.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace sspc::test {

// A damaged dictionary blob either fails with a decoding error or decodes
// to columns of unit (or zero) norm: never anything else.
inline void check_damaged_dictionary(const std::vector<std::uint8_t>& damaged, int bins, int bits,
                                     engine::DictionaryLayout layout) {
  try {
    const Eigen::MatrixXd d = engine::decode_dictionary(damaged, bins, bits, 64, layout);
    for (Eigen::Index c = 0; c < d.cols(); ++c) {
      const double n = d.col(c).norm();
      CHECK((n == 0 || std::abs(n - 1) < 1e-12));
    }
  } catch (const Error& e) {
    const ErrorCode c = e.code();
    CHECK((c == ErrorCode::Truncated || c == ErrorCode::Corrupted || c == ErrorCode::LimitExceeded));
  }
}

// A tile header whose region holds every point a test cloud can produce.
inline engine::TileHeader boundless_tile(const std::array<double, 3>& origin) {
  constexpr double kFar = 1e300;
  return {origin, {-kFar, -kFar, -kFar}, {kFar, kFar, kFar}};
}

// A whole tile payload around streams encoded with `params`: a boundless
// tile header first.
inline std::vector<std::uint8_t> tile_payload(std::span<const std::uint8_t> streams,
                                              const engine::CodecParameters& params) {
  engine::ByteWriter w;
  engine::write_tile_header(w, boundless_tile({0, 0, 0}), engine::tile_header_layout(params));
  w.write_bytes(streams);
  return w.take();
}

// A fresh directory, removed with everything in it at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() /
              ("sspc-codec-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Whole-file comparison that keeps megabytes out of assertion messages.
inline bool same_file_bytes(const std::string& a, const std::string& b) {
  const auto x = file_bytes(a), y = file_bytes(b);
  return !x.empty() && x == y;
}

inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline void write_ply(const std::string& path, const std::vector<double>& xyz,
                      bool double_precision = true) {
  io::PlyWriterOptions options;
  options.double_precision = double_precision;
  io::PlyWriter writer(path, xyz.size() / 3, options);
  io::PointBlock block;
  block.xyz = xyz;
  writer.write(block);
  writer.commit();
}

inline std::vector<double> read_ply_points(const std::string& path) {
  auto reader = io::open_ply_reader(path);
  return io::read_all(*reader).xyz;
}

// A generated surface sample, with and without its noise.
struct NoisyCloud {
  std::vector<double> clean;  // points on the surface
  std::vector<double> noisy;  // the same points with noise
};

// Waves and a bump whose radius of curvature (> 50) stays far above the
// patch radius the codec derives at unit spacing (~9).
inline double relief_height(double x, double y) {
  constexpr double kTau = 2 * std::numbers::pi;
  const double waves = 4.0 * std::sin(kTau * x / 96) * std::cos(kTau * y / 80);
  const double bump = 2.0 * std::exp(-((x - 120) * (x - 120) + (y - 90) * (y - 90)) / 800);
  return waves + bump;
}

// n random points uniform on a sphere of `radius` about `centre`, moved
// along the radius by Gaussian noise `sigma`.
inline NoisyCloud make_sphere(std::size_t n, double radius, const Eigen::Vector3d& centre,
                              double sigma, std::uint64_t seed) {
  CloudRng rng(seed);
  NoisyCloud r;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = rng.direction();
    push_point(r.clean, centre + radius * d);
    push_point(r.noisy, centre + (radius + sigma * rng.normal()) * d);
  }
  return r;
}

// side x side points of the relief on a jittered unit lattice, with
// Gaussian noise `sigma` along z.
inline NoisyCloud make_relief(int side, double sigma, std::uint64_t seed) {
  CloudRng rng(seed);
  NoisyCloud r;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const double x = i + rng.uniform(-0.35, 0.35);
      const double y = j + rng.uniform(-0.35, 0.35);
      const double z = relief_height(x, y);
      r.clean.insert(r.clean.end(), {x, y, z});
      r.noisy.insert(r.noisy.end(), {x, y, z + sigma * rng.normal()});
    }
  return r;
}

// Parameters shaped like derived ones, for tests that build records by hand.
inline engine::CodecParameters test_parameters(int atoms = 32, int bins = 16) {
  engine::CodecParameters p;
  p.radius = 1.0;
  p.bins = bins;
  p.min_neighbors = 16;
  p.seed_step = 1.0 / 8;
  p.atoms = atoms;
  p.sparsity = std::min(8, atoms);
  p.target_error = 0.01;
  p.omp_error = 0.005;
  p.coefficient_step = 0.08;
  p.direct_error = 0.03;
  p.direct_step = engine::direct_step_for(p.direct_error);
  return p;
}

// Distinct random direct cells within [base, base + span) per axis, in
// canonical order.
inline std::vector<engine::DirectCell> random_direct_cells(std::size_t n, std::uint64_t base, std::uint64_t span,
                                                           CloudRng& rng) {
  std::vector<engine::DirectCell> cells(n);
  for (auto& c : cells)
    for (auto& v : c) v = base + rng.below(span);
  engine::canonical_order(cells, engine::window_of(cells));
  return cells;
}

// Distinct random cells sorted in Morton order, as select_seeds returns them.
inline std::vector<engine::SeedCell> random_cells(std::size_t n, std::int32_t extent, CloudRng& rng) {
  std::set<std::uint64_t> seen;
  std::vector<engine::SeedCell> cells;
  while (cells.size() < n) {
    engine::SeedCell c;
    for (auto& v : c) v = static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(extent)));
    if (seen.insert(engine::morton_code(c)).second) cells.push_back(c);
  }
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return engine::morton_code(a) < engine::morton_code(b);
  });
  return cells;
}

// Random records over every field's full range. Empty records carry no
// density level (the stream stores none for them).
inline std::vector<engine::SeedRecord> random_records(std::size_t n, const engine::CodecParameters& p,
                                                      CloudRng& rng, std::int32_t extent = 1 << 21) {
  std::vector<engine::SeedRecord> records(n);
  const std::vector<engine::SeedCell> cells = random_cells(n, extent, rng);
  for (std::size_t i = 0; i < n; ++i) {
    engine::SeedRecord& r = records[i];
    r.cell = cells[i];
    r.frame.normal_u = static_cast<std::uint16_t>(rng.below(1u << p.normal_bits));
    r.frame.normal_v = static_cast<std::uint16_t>(rng.below(1u << p.normal_bits));
    r.frame.angle = static_cast<std::uint16_t>(rng.below(1u << p.angle_bits));
    if (rng.coin(0.5)) {
      r.support.extent.fill(engine::PatchSupport::kLevels);
    } else {
      for (auto& e : r.support.extent)
        e = static_cast<std::uint8_t>(rng.below(engine::PatchSupport::kLevels + 1));
    }
    for (int a = 0; a < p.atoms; ++a) {
      if (!rng.coin(0.2)) continue;
      r.code.atoms.push_back(static_cast<std::uint16_t>(a));
      const bool large = rng.coin(0.05);
      const auto magnitude = static_cast<std::int32_t>(large ? 1 + rng.below(1 << 24) : 1 + rng.below(40));
      r.code.levels.push_back(rng.coin(0.5) ? magnitude : -magnitude);
    }
    r.empty = rng.coin(0.1);
    constexpr auto kLevels =
        static_cast<std::uint64_t>(engine::kMaxDensityLevel - engine::kMinDensityLevel + 1);
    if (!r.empty)
      r.density_level = engine::kMinDensityLevel + static_cast<std::int32_t>(rng.below(kLevels));
  }
  return records;
}

inline bool same_record(const engine::SeedRecord& a, const engine::SeedRecord& b) {
  return a.cell == b.cell && a.frame.normal_u == b.frame.normal_u &&
         a.frame.normal_v == b.frame.normal_v && a.frame.angle == b.frame.angle &&
         a.support.extent == b.support.extent && a.code.atoms == b.code.atoms &&
         a.code.levels == b.code.levels && a.empty == b.empty && a.density_level == b.density_level;
}

// The one-sided Hausdorff distance from `from` to `to`: how far the input
// point worst served by the output is from it. Infinite for an empty `to`.
inline double farthest_from(const std::vector<double>& from, const std::vector<double>& to) {
  if (to.empty()) return INFINITY;
  const engine::PointKdTree tree(to);
  double worst = 0;
  std::uint32_t k = 0;
  double d_sq = 0;
  for (std::size_t i = 0; i < from.size(); i += 3) {
    REQUIRE(tree.knn_search(&from[i], 1, &k, &d_sq) == 1);
    worst = std::max(worst, std::sqrt(d_sq));
  }
  return worst;
}

}  // namespace sspc::test
