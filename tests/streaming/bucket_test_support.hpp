#pragma once
// Shared by the bucketing tests: synthetic clouds written as PLY, and a
// brute-force oracle for which tile owns a point and which tiles see it as
// halo, written from the tile boxes alone, independently of TileLayout's
// cell lookups.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"
#include "io/point_block.hpp"
#include "streaming/tile_layout.hpp"
#include "tests/io/io_test_support.hpp"

namespace sspc::streaming::test {

using io::test::require_error;
using io::test::Rng;
using io::test::TempDir;

// `n` points uniform in [0, w) x [0, h) x [0, 1); every `nan_every`-th one
// (when non-zero) gets a NaN coordinate, on a rotating axis.
inline io::PointBlock make_cloud(std::size_t n, double w, double h, std::uint64_t seed,
                                 std::size_t nan_every = 0, bool normals = false) {
  Rng rng(seed);
  io::PointBlock b;
  for (std::size_t i = 0; i < n; ++i) {
    double p[3] = {rng.uniform(0, w), rng.uniform(0, h), rng.uniform(0, 1)};
    if (nan_every != 0 && i % nan_every == nan_every - 1)
      p[i % 3] = std::numeric_limits<double>::quiet_NaN();
    b.xyz.insert(b.xyz.end(), p, p + 3);
    if (normals) {
      b.normals.push_back(static_cast<float>(rng.uniform(-1, 1)));
      b.normals.push_back(static_cast<float>(rng.uniform(-1, 1)));
      b.normals.push_back(1.0f);
    }
  }
  return b;
}

// Appends `n` points uniform in the x-y disc of radius `r` about (cx, cy).
inline void add_dense_spot(io::PointBlock& cloud, std::size_t n, double cx, double cy, double r,
                           std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = r * std::sqrt(rng.uniform(0, 1)), phi = rng.uniform(0, 6.283185307179586);
    cloud.xyz.insert(cloud.xyz.end(), {cx + rho * std::cos(phi), cy + rho * std::sin(phi), rng.uniform(0, 1)});
  }
}

inline void write_ply(const std::string& path, const io::PointBlock& block,
                      io::PlyEncoding encoding = io::PlyEncoding::BinaryLittleEndian) {
  io::PlyWriterOptions options;
  options.encoding = encoding;
  options.double_precision = true;
  options.write_normals = block.has_normals();
  io::PlyWriter writer(path, block.size(), options);
  writer.write(block);
  writer.commit();
}

inline io::PointBlock read_ply(const std::string& path) {
  auto reader = io::open_ply_reader(path);
  return io::read_all(*reader);
}

inline bool finite_point(const double* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// Half-open on x and y, except that the layout's outermost upper edges are
// closed.
inline bool owns(const TileLayout& layout, std::size_t tile, double x, double y) {
  const TileBox b = layout.box(tile);
  const TileBox all = layout.extent();
  const bool last_col = b.max[0] == all.max[0];
  const bool last_row = b.max[1] == all.max[1];
  const bool in_x = x >= b.min[0] && (x < b.max[0] || (last_col && x <= b.max[0]));
  const bool in_y = y >= b.min[1] && (y < b.max[1] || (last_row && y <= b.max[1]));
  return in_x && in_y;
}

inline bool single_cell(const CellRect& q) {
  return q.column_end - q.column_begin == 1 && q.row_end - q.row_begin == 1;
}

inline bool in_grown_box(const TileLayout& layout, std::size_t tile, double x, double y, double halo) {
  const TileBox b = layout.box(tile);
  return x >= b.min[0] - halo && x <= b.max[0] + halo && y >= b.min[1] - halo &&
         y <= b.max[1] + halo;
}

// What a bucket stores for p: its offset from the base, as a float.
inline void append_stored(std::vector<double>& out, const double* p, const std::array<double, 3>& base) {
  for (int a = 0; a < 3; ++a) out.push_back(base[a] + static_cast<double>(static_cast<float>(p[a] - base[a])));
}

// What TileBuckets::load must give for one tile: own points, then halo
// points, each in input order.
struct ExpectedTile {
  io::PointBlock points;
  std::uint64_t own = 0;
};

inline std::vector<ExpectedTile> expected_tiles(const TileLayout& layout, const io::PointBlock& cloud,
                                                double halo) {
  std::vector<io::PointBlock> own(layout.tile_count()), seen(layout.tile_count());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double* p = &cloud.xyz[3 * i];
    if (!finite_point(p)) continue;
    for (std::size_t t = 0; t < layout.tile_count(); ++t) {
      io::PointBlock* to = nullptr;
      if (owns(layout, t, p[0], p[1])) to = &own[t];
      else if (in_grown_box(layout, t, p[0], p[1], halo)) to = &seen[t];
      else continue;
      append_stored(to->xyz, p, layout.box(t).min);
      if (cloud.has_normals())
        to->normals.insert(to->normals.end(), &cloud.normals[3 * i], &cloud.normals[3 * i] + 3);
    }
  }
  std::vector<ExpectedTile> out(layout.tile_count());
  for (std::size_t t = 0; t < out.size(); ++t) {
    out[t].own = own[t].size();
    out[t].points = std::move(own[t]);
    auto& p = out[t].points;
    p.xyz.insert(p.xyz.end(), seen[t].xyz.begin(), seen[t].xyz.end());
    p.normals.insert(p.normals.end(), seen[t].normals.begin(), seen[t].normals.end());
  }
  return out;
}

}  // namespace sspc::streaming::test
