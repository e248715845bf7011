#pragma once
// File → .sspc, out of core:
//   pass 1   buckets the input into tiles of bounded point count, each with
//            a halo of width R from its neighbours (tile_bucketer);
//   sample   derives the parameters and learns one dictionary from a
//            spatially stratified sample of tiles (dictionary_pass);
//   pass 2   a tbb::parallel_pipeline: serial bucket reader → parallel
//            seeds, patches, sparse codes and coding per tile → serial
//            in-order container writer. The token count bounds memory.
// Output bytes do not depend on the thread count, nor on whether the job
// was resumed (CompressOptions::resume).
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_streams.hpp"
#include "io/attribute_blob.hpp"
#include "io/attribute_selection.hpp"
#include "io/region_filter.hpp"
#include "streaming/resource_plan.hpp"

namespace sspc::streaming {

struct ProgressEvent {
  const char* stage = "";  // "bucketing", "dictionary", "coding", "decoding"
  std::uint64_t tiles_done = 0;
  std::uint64_t tiles_total = 0;
  std::uint64_t points_done = 0;
  std::uint64_t points_total = 0;
  std::uint64_t files_done = 0;   // bucketing several files: those read so far in the current read
  std::uint64_t files_total = 0;  // 0: one file
  // Under MPI, on rank 0 while coding: each rank's points per second (the
  // counts above are then the sums over the ranks).
  std::vector<double> rank_rates;
};
using ProgressSink = std::function<void(const ProgressEvent&)>;

// A stage's counts, of one file and one process.
inline ProgressEvent progress_of(const char* stage, std::uint64_t tiles_done, std::uint64_t tiles_total,
                                 std::uint64_t points_done, std::uint64_t points_total) {
  ProgressEvent e;
  e.stage = stage;
  e.tiles_done = tiles_done;
  e.tiles_total = tiles_total;
  e.points_done = points_done;
  e.points_total = points_total;
  return e;
}

struct CompressOptions {
  // One point file, or several read as one scene (city tiles) in a canonical
  // order: by file name, then path, so their order changes no byte.
  std::vector<std::string> inputs;
  std::string output;
  std::string temp_dir;             // empty: the output's directory
  engine::CodecOptions codec;
  int threads = 0;                  // 0: all cores
  std::uint64_t memory_budget = kDefaultMemoryBudget;
  std::uint64_t tile_points = 0;    // 0: from the memory budget
  std::size_t training_patches = 4096;
  int dictionary_iterations = 5;
  bool grow_dictionary = false;     // add atoms until the error target is met
  // Whether the tile coder keeps the large blocks its tiles free for the
  // next ones (streaming/large_block_cache.hpp). A process whose allocator
  // keeps freed memory itself (sspc::tune_process_allocator, which the
  // command line calls) gains nothing from it: the blocks kept aside would
  // stand beside what the allocator keeps (10 M points: a peak 13 % higher).
  bool keep_freed_blocks = true;
  // In a file of several tiles, those whose surface is flat over sqrt(2) R
  // take that radius: fewer bits at equal D2 PSNR, but a lower ceiling on a
  // flat tile's accuracy (its height maps are coarser), so a given --error
  // is met less closely.
  bool flat_radius = false;
  // In a one-tile file, R grows from the density's radius by half octaves
  // while sampled height maps still follow the points within --error
  // (streaming/dictionary_pass.cpp): a denser scan of a surface then costs
  // about what a sparser one does, but the error is met less closely.
  bool surface_radius = false;
  io::AttributeSelection attributes;               // which of the input's to keep: all by default
  // Only the input points inside this box (x0, y0, z0, x1, y1, z1, closed),
  // as if the input were a cropped copy; a COPC file reads only the octree
  // nodes that meet it.
  std::optional<io::RegionBox> crop;
  // XYZ inputs: the zero-based columns of x y z [nx ny nz]
  // (io::PointReaderOptions::xyz_columns); empty: from the header line.
  std::vector<std::size_t> xyz_columns;
  std::map<std::string, double> attribute_steps;  // continuous ones, by name: the step to code within
  // Every input point decoded once, within codec.max_error of itself (by
  // default the input's LAS scale), with its own attributes: no patches
  // (streaming/kept_tiles.hpp).
  bool keep_points = false;
  // Resumable: the tiles finished go to a journal beside the output as they
  // are done, and those a journal of the same job already holds are taken
  // from it rather than coded again (streaming/job_journal.hpp). The
  // journal is removed once the output is complete; a failed or killed run
  // leaves it for the next one.
  bool resume = false;
  ProgressSink progress;            // called from one thread at a time; may be empty
};

struct CompressionReport {
  std::uint64_t points_in = 0;
  std::uint64_t dropped_non_finite = 0;
  std::uint64_t uncovered = 0;      // outliers: no seed within R
  std::uint64_t seeds = 0;
  std::uint64_t direct_points = 0;  // coded directly where patches miss
  std::uint64_t swept_points = 0;   // of those, coded as a spinning sensor's sweeps
  std::uint64_t tiles = 0;
  std::uint64_t bytes = 0;          // whole file
  std::size_t dictionary_bytes = 0;
  std::array<std::size_t, engine::kTileStreamCount> stream_bytes{};
  engine::CodecParameters params;
  double dictionary_rms = 0;
  std::vector<io::StoredAttribute> attributes;  // kept, as stored
  std::uint64_t attribute_bytes = 0;             // every tile's attribute sections
  // The encoder's sample of the error it achieved, over every tile coded
  // with patches (engine::SampledError); empty for kept points.
  engine::SampledError achieved;
  std::vector<std::string> dropped_fields;       // what the input has that is not kept
  std::vector<std::string> notes;                // how several files were merged; journal parts not used
  std::uint64_t resumed_tiles = 0;               // taken from the journal, not coded
  // Under MPI, on rank 0: pass 1 on each rank (docs/scaling.md).
  struct SplitPass1 {
    std::vector<std::uint64_t> points_read;  // of the input (inside --bbox), each of the three reads
    std::vector<double> cpu_seconds;         // all the rank's threads
    double wall_seconds = 0;                 // rank 0's, to the end of pass 1
  } pass1;
  // Under MPI, on rank 0: the coding stage on each rank.
  struct SplitCoding {
    std::vector<std::uint64_t> tiles;   // coded or read back from the journal
    std::vector<std::uint64_t> points;  // own points of those tiles
    std::vector<double> seconds;        // from the rank's first tile to its last
  } coding;
  double seconds = 0;
};

CompressionReport compress_file(const CompressOptions& options);

}  // namespace sspc::streaming
