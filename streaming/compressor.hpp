#pragma once
// File → .sspc: loads the cloud, runs the engine's tile stages with TBB over
// seed ranges, learns the dictionary on a sample of patches and writes the
// container. Output bytes do not depend on the thread count.
#include <array>
#include <cstdint>
#include <string>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_streams.hpp"

namespace sspc::streaming {

struct CompressOptions {
  std::string input;
  std::string output;
  engine::CodecOptions codec;
  int threads = 0;                  // 0: all cores
  std::size_t training_patches = 4096;
  int dictionary_iterations = 5;
  bool grow_dictionary = false;     // add atoms until the error target is met
};

struct CompressionReport {
  std::uint64_t points_in = 0;
  std::uint64_t dropped_non_finite = 0;
  std::uint64_t uncovered = 0;      // outliers: no seed within R
  std::uint64_t seeds = 0;
  std::uint64_t bytes = 0;          // whole file
  std::size_t dictionary_bytes = 0;
  std::array<std::size_t, engine::kTileStreamCount> stream_bytes{};
  engine::CodecParameters params;
  double dictionary_rms = 0;
  double seconds = 0;
};

CompressionReport compress_file(const CompressOptions& options);

}  // namespace sspc::streaming
