#pragma once
// Pass 2 of compression, the part every process of a job shares: a tile's
// points to the bytes the container takes for it, and the pipeline that
// codes a list of tiles in parallel and hands them on in order. What the
// tiles are coded with (TileCodingContext) is fixed before the first one,
// so a tile gives the same bytes in whichever process, and on however
// many threads, it is coded.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "io/attribute_blob.hpp"
#include "streaming/dictionary_pass.hpp"
#include "streaming/large_block_cache.hpp"
#include "streaming/tile_encoding.hpp"

namespace sspc::streaming {

class JobJournal;  // streaming/job_journal.hpp

// A tile as the container stores it, with the counts the report sums.
struct FinishedTile {
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> attribute_section;  // empty without attributes
  std::array<double, 3> region_min{};
  std::array<double, 3> region_max{};
  std::uint64_t own_points = 0;
  std::uint64_t seeds = 0;          // refused patches left out
  std::uint64_t direct_points = 0;
  std::uint64_t swept_points = 0;
  std::uint64_t uncovered = 0;
  std::array<std::uint64_t, engine::kTileStreamCount> stream_bytes{};
  engine::SampledError achieved;  // none for kept points, each within its bound
  bool operator==(const FinishedTile&) const = default;
};

// Little-endian bytes, for a journal that may be read on another host.
std::vector<std::uint8_t> serialize_finished_tile(const FinishedTile& tile);
// Throws Truncated or Corrupted naming `where`.
FinishedTile parse_finished_tile(std::span<const std::uint8_t> bytes, const std::string& where);

// How each tile's patch radius is chosen: the container's everywhere, or
// per tile from its density (and, with grow_where_flat, its flatness),
// grown as the container's was by the error (the parameters'
// radius_growth).
struct RadiusRule {
  bool per_tile = false;
  bool grow_where_flat = false;
};

// What every tile of one job is coded with.
struct TileCodingContext {
  CloudFrame frame;
  engine::CodecParameters params;
  Eigen::MatrixXd atoms;                          // the container's dictionary, as the decoder rebuilds it
  RadiusRule rule;
  std::vector<io::StoredAttribute> attributes;    // as stored; empty: none
};

// A tile's points by its number in the layout; called from one thread at a time.
using TileLoader = std::function<TilePoints(std::size_t tile)>;

// What the reading stage hands to the coding stage: a tile's points, a tile
// the dictionary pass already prepared, or one the journal holds.
struct TileWork {
  std::size_t tile = 0;
  TilePoints points;
  std::unique_ptr<TileEncoding> ready;
  std::shared_ptr<FinishedTile> finished;
};

class TileCoder {
 public:
  // sample: the dictionary pass, whose prepared tile (of a one-tile input)
  // is taken over; may be null. label names the tiles' source in messages.
  // kept_block_bytes: how much freed memory the coder keeps for its next
  // tiles (ResourcePlan::kept_block_bytes).
  TileCoder(const TileCodingContext& context, TileLoader load, DictionaryPass* sample, std::string label,
            std::size_t kept_block_bytes);

  // Serial: the tile's points read, or its prepared state taken over.
  std::shared_ptr<TileWork> open(std::size_t tile);
  // Parallel: everything else, the tile's own stages in parallel as well.
  FinishedTile code(TileWork& work) const;

 private:
  // Takes the surface out of `encoded`.
  std::vector<std::uint8_t> code_attributes(engine::EncodedTile& encoded, const io::PointBlock& input,
                                            std::size_t own) const;

  // Before the tiles that allocate from it. Mutable: coding tiles, which
  // changes nothing a caller sees, takes and gives back its blocks.
  mutable LargeBlockCache memory_;
  const TileCodingContext& context_;
  engine::BatchOmp omp_;
  TileLoader load_;
  DictionaryPass* sample_;
  std::string label_;
};

// Codes `tiles` (layout numbers) on the calling task arena with `tokens`
// tiles in flight and calls `take(position, tile)` in list order, from one
// thread at a time. With a journal, a tile it holds is read back rather
// than coded, and every tile coded is recorded as soon as it is done,
// before it waits for its turn. An exception from any stage cancels the
// rest and is rethrown here. Returns the number of tiles read back.
std::size_t code_tiles(TileCoder& coder, const std::vector<std::size_t>& tiles, std::size_t tokens, JobJournal* journal,
                const std::function<void(std::size_t position, const FinishedTile& tile)>& take);

}  // namespace sspc::streaming
