#pragma once
// Shared by the bucketing tests: synthetic clouds written as PLY, and a
// brute-force oracle for which tile owns a point and which tiles see it as
// halo, written independently of TileGrid's cell arithmetic.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"
#include "io/point_block.hpp"
#include "streaming/tile_grid.hpp"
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

// Half-open on x and y, except that the grid's outermost upper edges are
// closed.
inline bool owns(const TileGrid& grid, std::size_t tile, double x, double y) {
  const TileBox b = grid.box(tile);
  const bool last_col = tile % grid.columns() == grid.columns() - 1;
  const bool last_row = tile / grid.columns() == grid.rows() - 1;
  const bool in_x = x >= b.min[0] && (x < b.max[0] || (last_col && x <= b.max[0]));
  const bool in_y = y >= b.min[1] && (y < b.max[1] || (last_row && y <= b.max[1]));
  return in_x && in_y;
}

inline bool in_grown_box(const TileGrid& grid, std::size_t tile, double x, double y, double halo) {
  const TileBox b = grid.box(tile);
  return x >= b.min[0] - halo && x <= b.max[0] + halo && y >= b.min[1] - halo &&
         y <= b.max[1] + halo;
}

// What one tile's bucket must hold, in input order.
struct ExpectedBucket {
  std::vector<double> xyz;
  std::vector<float> normals;
  std::vector<std::uint8_t> flags;
};

inline std::vector<ExpectedBucket> expected_buckets(const TileGrid& grid, const io::PointBlock& cloud,
                                                    double halo) {
  std::vector<ExpectedBucket> out(grid.tile_count());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double* p = &cloud.xyz[3 * i];
    if (!finite_point(p)) continue;
    for (std::size_t t = 0; t < grid.tile_count(); ++t) {
      std::uint8_t flag;
      if (owns(grid, t, p[0], p[1])) flag = 0;
      else if (in_grown_box(grid, t, p[0], p[1], halo)) flag = 1;
      else continue;
      out[t].xyz.insert(out[t].xyz.end(), p, p + 3);
      if (cloud.has_normals())
        out[t].normals.insert(out[t].normals.end(), &cloud.normals[3 * i], &cloud.normals[3 * i] + 3);
      out[t].flags.push_back(flag);
    }
  }
  return out;
}

}  // namespace sspc::streaming::test
