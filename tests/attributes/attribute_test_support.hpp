#pragma once
// Clouds with attributes for the attribute tests: generated ones, the two
// real scans of the shared data (read here, as the io readers do not hand
// out these properties), and a simulated resampling that plays the
// decoder's part.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "tests/coding/test_random.hpp"

namespace sspc::test {

struct AttributedCloud {
  std::vector<double> xyz;  // 3 per point
  // One vector per attribute, named in `names`, one value per point.
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;

  std::size_t size() const { return xyz.size() / 3; }
  const std::vector<double>& attribute(const std::string& name) const {
    return values[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  }
};

inline std::vector<char> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// A binary little-endian PLY whose vertex element is exactly float x, y, z,
// intensity (the KITTI frame of the shared data). Empty when unreadable.
inline AttributedCloud read_xyz_intensity_ply(const std::string& path) {
  const std::vector<char> bytes = read_file_bytes(path);
  AttributedCloud cloud;
  const std::string text(bytes.begin(), bytes.begin() + std::min<std::size_t>(bytes.size(), 4096));
  const std::size_t end = text.find("end_header\n");
  const std::size_t vertex = text.find("element vertex ");
  if (end == std::string::npos || vertex == std::string::npos) return cloud;
  const std::size_t n = std::stoul(text.substr(vertex + 15));
  const char* p = bytes.data() + end + 11;
  if (bytes.size() < end + 11 + 16 * n) return cloud;
  cloud.names = {"intensity"};
  cloud.values.resize(1);
  for (std::size_t i = 0; i < n; ++i, p += 16) {
    for (int a = 0; a < 3; ++a) cloud.xyz.push_back(load<float>(p + 4 * a));
    cloud.values[0].push_back(load<float>(p + 12));
  }
  return cloud;
}

// LAS 1.2 point format 3 (autzen_trim.las): intensity, classification,
// return number, GPS time, red, green, blue.
inline AttributedCloud read_las_format3(const std::string& path) {
  const std::vector<char> bytes = read_file_bytes(path);
  AttributedCloud cloud;
  if (bytes.size() < 227) return cloud;
  const auto offset = load<std::uint32_t>(&bytes[96]);
  const auto record = load<std::uint16_t>(&bytes[105]);
  const auto n = load<std::uint32_t>(&bytes[107]);
  double scale[3], origin[3];
  for (int a = 0; a < 3; ++a) {
    scale[a] = load<double>(&bytes[131 + 8 * a]);
    origin[a] = load<double>(&bytes[155 + 8 * a]);
  }
  if (bytes[104] != 3 || record < 34 || bytes.size() < offset + std::size_t{record} * n) return cloud;
  cloud.names = {"intensity", "classification", "return number", "gps time", "red", "green", "blue"};
  cloud.values.resize(cloud.names.size());
  for (std::size_t i = 0; i < n; ++i) {
    const char* r = &bytes[offset + record * i];
    for (int a = 0; a < 3; ++a) cloud.xyz.push_back(load<std::int32_t>(r + 4 * a) * scale[a] + origin[a]);
    cloud.values[0].push_back(load<std::uint16_t>(r + 12));
    cloud.values[1].push_back(static_cast<std::uint8_t>(r[15]) & 31);
    cloud.values[2].push_back(static_cast<std::uint8_t>(r[14]) & 7);
    cloud.values[3].push_back(load<double>(r + 20));
    for (int c = 0; c < 3; ++c) cloud.values[4 + c].push_back(load<std::uint16_t>(r + 28 + 2 * c));
  }
  return cloud;
}

// A stand-in for a decoded cloud: the input points, `drop` of them left out,
// each moved by a uniform offset in [-jitter, jitter] per axis, in an order
// of their own (reversed).
inline std::vector<double> simulated_decoding(std::span<const double> xyz, double jitter, double drop,
                                              std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<double> out;
  for (std::size_t i = xyz.size() / 3; i-- > 0;) {
    if (rng.bernoulli(drop)) continue;
    for (int a = 0; a < 3; ++a) out.push_back(xyz[3 * i + a] + jitter * (2 * rng.uniform() - 1));
  }
  return out;
}

// Of each point of `queries`, the nearest point of `points` (equal
// distances: the lowest index), by exhaustive search.
inline std::vector<std::uint32_t> brute_force_nearest(std::span<const double> queries,
                                                      std::span<const double> points) {
  std::vector<std::uint32_t> out(queries.size() / 3);
  for (std::size_t q = 0; q < out.size(); ++q) {
    double best = INFINITY;
    for (std::size_t i = 0; i < points.size() / 3; ++i) {
      double d = 0;
      for (int a = 0; a < 3; ++a) d += (queries[3 * q + a] - points[3 * i + a]) * (queries[3 * q + a] - points[3 * i + a]);
      if (d < best) best = d, out[q] = static_cast<std::uint32_t>(i);
    }
  }
  return out;
}

inline double squared_distance(std::span<const double> a, std::size_t i, std::span<const double> b, std::size_t j) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (a[3 * i + k] - b[3 * j + k]) * (a[3 * i + k] - b[3 * j + k]);
  return d;
}

// Points on a wavy sheet, in random order, with a smooth attribute and a
// categorical one (bands of 4 classes).
inline AttributedCloud generated_cloud(std::size_t n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  AttributedCloud c;
  c.names = {"smooth", "class"};
  c.values.resize(2);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 10 * rng.uniform(), y = 10 * rng.uniform();
    const double z = std::sin(x) * std::cos(0.7 * y);
    c.xyz.insert(c.xyz.end(), {x, y, z});
    c.values[0].push_back(100 + 40 * std::sin(0.5 * x + 0.3 * y) + 2 * rng.uniform());
    c.values[1].push_back(static_cast<double>(static_cast<int>(x + 0.5 * y) % 4));
  }
  return c;
}

}  // namespace sspc::test
