#pragma once
// The sample stage of compression: a few tiles spread over the layout stand
// for the whole input. Their density gives the parameters and their patches
// train the one dictionary stored in the container. Tiles prepared here are
// kept, within a point budget, so pass 2 does not build them again.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "streaming/tile_bucketer.hpp"
#include "streaming/tile_encoding.hpp"

namespace sspc::streaming {

struct DictionaryPassOptions {
  engine::CodecOptions codec;
  std::size_t max_tiles = 8;         // tiles in the sample
  std::size_t training_patches = 4096;
  int iterations = 5;
  bool grow = false;
  std::uint64_t cached_points = 0;   // prepared tiles kept up to this many points
};

// Tiles with own points, evenly spread over the layout order (which walks
// the extent region by region, so the sample is spatially stratified).
std::vector<std::size_t> sample_tiles(const TileBuckets& buckets, std::size_t max_tiles);

TilePoints load_tile(const TileBuckets& buckets, std::size_t tile);

class DictionaryPass {
 public:
  DictionaryPass(const TileBuckets& buckets, const CloudFrame& frame, DictionaryPassOptions options);

  // The codec parameters from the sample's density, R at most the halo the
  // buckets were made with. Throws InvalidArgument for an input with no
  // usable points.
  engine::CodecParameters derive_parameters();
  // Prepares the sampled tiles with `params` (which must outlive the kept
  // tiles and may be updated afterwards) and learns the dictionary.
  engine::EncodedDictionary learn(const engine::CodecParameters& params, double& rms);

  // A prepared tile kept for reuse, or nullptr.
  std::unique_ptr<TileEncoding> take(std::size_t tile);

 private:
  std::unique_ptr<TileEncoding> open(std::size_t tile);
  void keep_or_drop(std::unique_ptr<TileEncoding> t);

  const TileBuckets& buckets_;
  CloudFrame frame_;
  DictionaryPassOptions options_;
  std::vector<std::size_t> sample_;
  std::map<std::size_t, std::unique_ptr<TileEncoding>> kept_;
  std::uint64_t kept_points_ = 0;
};

}  // namespace sspc::streaming
