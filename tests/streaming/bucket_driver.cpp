// Buckets a point file (or a synthetic cloud of N points it writes first)
// and prints the tile statistics and the bucket bytes on disk next to the
// input's size; run under /usr/bin/time -v to see pass 1's peak memory.
//   sspc_bucket_driver <input.ply | points> <work dir> [target_points] [halo]
// Without a halo, the radius whose disc holds 256 points at the density
// measured on the probe is used, as the codec's default radius is.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"
#include "io/ply_writer.hpp"
#include "streaming/tile_bucketer.hpp"

namespace {

// splitmix64 mapped to [0, 1).
struct Rng {
  std::uint64_t state;
  double unit() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// Written in blocks so the driver itself never holds the cloud either.
void write_cloud(const std::string& path, std::uint64_t n) {
  sspc::io::PlyWriterOptions options;
  sspc::io::PlyWriter writer(path, n, options);
  Rng rng{1};
  sspc::io::PointBlock block;
  for (std::uint64_t done = 0; done < n;) {
    block.clear();
    for (int i = 0; i < 65536 && done < n; ++i, ++done) {
      const double x = 1000 * rng.unit(), y = 1000 * rng.unit();
      block.xyz.insert(block.xyz.end(), {x, y, 0.01 * (x + y) + rng.unit()});
    }
    writer.write(block);
  }
  writer.commit();
}

double probe_radius(const sspc::streaming::PointProbe& probe) {
  if (probe.points.size() < 2) return 0;
  const sspc::engine::PointKdTree tree{std::span<const double>(probe.points.xyz)};
  return sspc::engine::whole_from_share(sspc::engine::estimate_spacing(tree), probe.kept_fraction).radius_holding(256);
}

std::uintmax_t directory_bytes(const std::string& dir) {
  std::uintmax_t bytes = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) bytes += e.file_size();
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <input.ply | points> <work dir> [target_points] [halo]\n", argv[0]);
    return 2;
  }
  try {
    const std::string dir = argv[2];
    std::filesystem::create_directories(dir);
    std::string input = argv[1];
    const bool generated = !std::filesystem::is_regular_file(input);
    if (generated) {
      input = dir + "/driver-cloud.ply";
      write_cloud(input, std::strtoull(argv[1], nullptr, 10));
    }
    sspc::streaming::BucketingOptions options;
    options.inputs = {input};
    options.temp_dir = dir;
    options.target_points = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1000000;
    const double halo = argc > 4 ? std::strtod(argv[4], nullptr) : -1;
    options.halo_for = [halo](const sspc::streaming::PointProbe& probe) {
      return halo >= 0 ? halo : probe_radius(probe);
    };
    const auto buckets = sspc::streaming::bucket_points(options);
    std::uint64_t halo_records = 0, max_own = 0;
    for (std::size_t t = 0; t < buckets.tile_count(); ++t) {
      halo_records += buckets.counts(t).halo;
      max_own = std::max(max_own, buckets.counts(t).own);
    }
    const std::uintmax_t bucket_bytes = directory_bytes(buckets.directory());
    const std::uintmax_t input_bytes = std::filesystem::file_size(input);
    std::printf("points %llu tiles %zu (cells %zu x %zu) halo %.4g max own %llu halo records %llu\n"
                "bucket bytes %llu input bytes %llu ratio %.4f\n",
                static_cast<unsigned long long>(buckets.point_count()), buckets.tile_count(),
                buckets.layout().cells().columns(), buckets.layout().cells().rows(), buckets.halo(),
                static_cast<unsigned long long>(max_own), static_cast<unsigned long long>(halo_records),
                static_cast<unsigned long long>(bucket_bytes), static_cast<unsigned long long>(input_bytes),
                static_cast<double>(bucket_bytes) / static_cast<double>(input_bytes));
    if (generated) std::filesystem::remove(input);
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
