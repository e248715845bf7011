// Writes a synthetic cloud of N points and buckets it, printing the tile
// statistics; run under /usr/bin/time -v to see pass 1's peak memory.
//   sspc_bucket_driver <points> <work dir> [target_points] [halo]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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
  options.double_precision = true;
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <points> <work dir> [target_points] [halo]\n", argv[0]);
    return 2;
  }
  try {
    const std::uint64_t n = std::strtoull(argv[1], nullptr, 10);
    const std::string dir = argv[2];
    std::filesystem::create_directories(dir);
    const std::string input = dir + "/driver-cloud.ply";
    write_cloud(input, n);
    sspc::streaming::BucketingOptions options;
    options.input = input;
    options.temp_dir = dir;
    options.target_points = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 100000;
    options.halo = argc > 4 ? std::strtod(argv[4], nullptr) : 2.0;
    const auto buckets = sspc::streaming::bucket_points(options);
    std::uint64_t halo = 0;
    for (std::size_t t = 0; t < buckets.tile_count(); ++t) halo += buckets.counts(t).halo;
    std::printf("points %llu tiles %zu (%zu x %zu, side %.3f) halo records %llu\n",
                static_cast<unsigned long long>(buckets.point_count()), buckets.tile_count(),
                buckets.grid().columns(), buckets.grid().rows(), buckets.grid().tile_size(),
                static_cast<unsigned long long>(halo));
    std::filesystem::remove(input);
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
