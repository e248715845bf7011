#pragma once
// The sample stage of compression: a few tiles spread over the layout stand
// for the whole input. A window of each (the whole tile when there is only
// one) gives the density behind the parameters and the patches that train
// the one dictionary stored in the container. The windows together hold
// about training_patches x 128 points, so the sample costs the same for 5 M
// and for 500 M input points. A single tile prepared here is kept, so pass 2
// does not build it again.
#include <cstddef>
#include <cstdint>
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
  bool surface_radius = false;  // CompressOptions::surface_radius
};

// The tiles that own at least one point, in layout order.
std::vector<std::size_t> occupied_tiles(const TileBuckets& buckets);

// Tiles with own points, evenly spread over the layout order (which walks
// the extent region by region, so the sample is spatially stratified).
std::vector<std::size_t> sample_tiles(const TileBuckets& buckets, std::size_t max_tiles);

TilePoints load_tile(const TileBuckets& buckets, std::size_t tile);
// The same, handing over a tile held in memory (TileBuckets::hand_over).
TilePoints take_tile(TileBuckets& buckets, std::size_t tile);

class DictionaryPass {
 public:
  // A one-tile input's points are handed over to the pass, which codes
  // them (take).
  DictionaryPass(TileBuckets& buckets, const CloudFrame& frame, DictionaryPassOptions options);

  // The codec parameters from the sample's density, R at most the halo the
  // buckets were made with, with how far the error grew R
  // (CodecParameters::radius_growth). Throws InvalidArgument for an input with no
  // usable points.
  engine::CodecParameters derive_parameters();
  // Prepares the sampled tiles with `params` (which must outlive the kept
  // tiles and may be updated afterwards) and learns the dictionary.
  engine::EncodedDictionary learn(const engine::CodecParameters& params, double& rms);

  // The prepared tile of a one-tile input, once; nullptr otherwise.
  std::unique_ptr<TileEncoding> take(std::size_t tile);
  // The one tile's points back to the buckets, for a one-tile input that
  // will not be coded with patches after all. Throws Internal otherwise.
  void hand_back();

  // Seeds of the sampled windows, and the patches the whole cloud is
  // expected to hold from them (after learn).
  std::uint64_t sample_seeds() const { return sample_seeds_; }
  double expected_patches() const { return expected_patches_; }

 private:
  // Half octaves above the density's radius (params.radius) that the
  // sampled height maps allow at params.target_error.
  int surface_steps(const engine::CodecParameters& params, double noise);

  TileBuckets& buckets_;
  CloudFrame frame_;
  DictionaryPassOptions options_;
  std::vector<std::size_t> sample_;
  std::vector<std::unique_ptr<TileEncoding>> windows_;
  std::uint64_t sample_seeds_ = 0;
  double expected_patches_ = 0;
};

}  // namespace sspc::streaming
