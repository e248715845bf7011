#pragma once
// .sspc → point file: reads header, dictionary and index, then decodes the
// tiles (seed ranges in parallel with TBB) and writes the points in tile and
// seed order, so the output does not depend on the thread count.
#include <cstdint>
#include <string>

namespace sspc::streaming {

struct DecompressOptions {
  std::string input;
  std::string output;
  int threads = 0;  // 0: all cores
};

struct DecompressionReport {
  std::uint64_t points_out = 0;
  std::uint64_t seeds = 0;
  std::uint64_t tiles = 0;
  double seconds = 0;
};

DecompressionReport decompress_file(const DecompressOptions& options);

}  // namespace sspc::streaming
