#pragma once
// Shared by the synth tests: draining a generator, fitting planes, checking
// thrown error codes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/point_block.hpp"
#include "tests/error_test_support.hpp"
#include "tools/synth/spinning_scan.hpp"
#include "tools/synth/world_pose.hpp"

namespace sspc::tools::test {

// A spinning sensor's frame as `options` make it, carried into the world
// by `pose`, as x0 y0 z0 x1 ...
inline std::vector<double> posed_frame(const SpinningScanOptions& options, const WorldPose& pose) {
  SpinningScanGenerator generator(options);
  std::vector<double> xyz;
  io::PointBlock block;
  while (generator.next(block, 65536) > 0) {
    pose.apply(block);
    xyz.insert(xyz.end(), block.xyz.begin(), block.xyz.end());
  }
  return xyz;
}

// All points of `source` (anything with next(PointBlock&, size_t)), read
// `block_points` at a time, as x0 y0 z0 x1 ...
template <class Source>
std::vector<double> drain(Source& source, std::size_t block_points) {
  std::vector<double> xyz;
  io::PointBlock block;
  while (source.next(block, block_points) > 0) {
    REQUIRE(block.size() <= block_points);
    REQUIRE_FALSE(block.has_normals());
    xyz.insert(xyz.end(), block.xyz.begin(), block.xyz.end());
  }
  return xyz;
}

// The same points as a binary float PLY holds them.
template <class Source>
std::vector<float> drain_as_float(Source& source, std::size_t block_points) {
  std::vector<float> out;
  for (const double v : drain(source, block_points)) out.push_back(static_cast<float>(v));
  return out;
}

// Least-squares plane z = a + b x + c y through `xyz`; returns the RMS of the
// residuals corrected for the three fitted parameters, an unbiased estimate
// of the noise sigma.
inline double plane_fit_sigma(const std::vector<double>& xyz) {
  const std::size_t n = xyz.size() / 3;
  REQUIRE(n > 10);
  double mx = 0, my = 0, mz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += xyz[3 * i];
    my += xyz[3 * i + 1];
    mz += xyz[3 * i + 2];
  }
  mx /= n;
  my /= n;
  mz /= n;
  // Centred normal equations: [sxx sxy; sxy syy] (b c) = (sxz syz).
  double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = xyz[3 * i] - mx, y = xyz[3 * i + 1] - my, z = xyz[3 * i + 2] - mz;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
    sxz += x * z;
    syz += y * z;
  }
  const double det = sxx * syy - sxy * sxy;
  REQUIRE(det > 0);
  const double b = (sxz * syy - syz * sxy) / det;
  const double c = (sxx * syz - sxy * sxz) / det;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (xyz[3 * i + 2] - mz) - b * (xyz[3 * i] - mx) - c * (xyz[3 * i + 1] - my);
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(n - 3));
}

using sspc::test::require_error;

}  // namespace sspc::tools::test
