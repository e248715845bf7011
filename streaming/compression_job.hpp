#pragma once
// What compress_file decides before it codes the first tile: pass 1 (the
// buckets) and the sample (parameters, dictionary), with the container's
// header and blobs and the list of tiles to code. One process prepares a
// job; the processes that code its tiles need only its TileCodingContext
// and the bucket files (streaming/mpi_compression.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <tbb/task_arena.h>

#include "engine/codec/codec_parameters.hpp"
#include "io/container_format.hpp"
#include "streaming/compressor.hpp"
#include "streaming/dictionary_pass.hpp"
#include "streaming/resource_plan.hpp"
#include "streaming/tile_bucketer.hpp"
#include "streaming/tile_coding.hpp"

namespace sspc::streaming {

struct PreparedCompression {
  explicit PreparedCompression(TileBuckets b) : buckets(std::move(b)) {}

  TileBuckets buckets;
  std::optional<DictionaryPass> sample;  // refers to buckets; none for kept points
  TileCodingContext context;
  // The tiles with own points, in layout order: container tile i is tiles[i].
  std::vector<std::size_t> tiles;
  io::ContainerHeader header;
  std::vector<std::uint8_t> parameters;
  std::vector<std::uint8_t> dictionary;
  std::vector<std::uint8_t> metadata;
  std::vector<std::uint8_t> attribute_blob;  // empty: no attributes (version 5)
  // What is known before coding: input counts, parameters, dictionary,
  // attributes, dropped fields, notes.
  CompressionReport report;
  // Of everything the tiles' bytes depend on (streaming/job_journal.hpp).
  std::uint64_t journal_key = 0;
};

// Pass 1 and the sample on `arena`'s threads. Throws what bucketing and the
// dictionary pass throw, messages naming the input.
std::unique_ptr<PreparedCompression> prepare_compression(const CompressOptions& options, const ResourcePlan& plan,
                                                         tbb::task_arena& arena);

// Pass 1 alone, on `arena`'s threads: this process alone (group null), or
// its share of the input in `group` (collective; streaming/tile_bucketer.hpp).
TileBuckets bucket_input(const CompressOptions& options, const ResourcePlan& plan, tbb::task_arena& arena,
                         const BucketingGroup* group);

// The sample and the rest of the preparation, from pass 1's buckets.
std::unique_ptr<PreparedCompression> prepare_compression(const CompressOptions& options, tbb::task_arena& arena,
                                                         TileBuckets pass1);

// Loads tiles from the job's buckets (the one in-memory tile handed over).
TileLoader bucket_loader(PreparedCompression& job);

// Whether the file's head waits for its tiles, which may then leave the
// dictionary out: a job of one tile (the decision waits for that tile
// alone), kept points aside (their dictionary is one zero atom already). A
// job of many tiles writes its head before its first tile.
// From the tile count and the parameters, which every rank of an MPI job holds.
bool dictionary_waits_for_tiles(std::size_t tiles, const engine::CodecParameters& params);

// For a file whose tiles code no patch (every point direct, as under a
// tight --max-error): the parameters of one zero atom and its dictionary,
// which no tile reads, in place of the learnt one (on a 40 K-point range
// scan, 876 bytes of 20,743), in the job and in `report`. The tiles' bytes
// do not depend on the atoms when they have no seeds.
void leave_out_dictionary(PreparedCompression& job, CompressionReport& report);

// Adds a finished tile's counts to the report.
void count_tile(CompressionReport& report, const FinishedTile& tile);

}  // namespace sspc::streaming
