#pragma once
// One ordered point file from an MPI decode whose ranks each decode a
// contiguous run of the tiles. The ranks after the first write their runs
// side by side, as parts in binary PLY of double coordinates (every value
// kept exactly); rank 0 writes its own run straight into the output and
// then the parts in rank order, through the writer the decoder opened for
// it, so the file holds the points, header and frame a single process
// writes. The last pass is serial, at the writer's speed: `--split` skips
// it when one file per rank will do.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "streaming/compressor.hpp"

namespace sspc::streaming {

// A part's writer options for an output written with `final`: binary PLY,
// doubles, the same attributes, no frame. Throws InvalidArgument naming the
// attribute when one is a 64-bit integer, which PLY cannot carry exactly.
io::PointWriterOptions rank_part_options(const io::PointWriterOptions& final);

// "<directory>/part-<rank>.ply"
std::string rank_part_path(const std::string& directory, int rank);

// Rank 0's writer: the decoder writes rank 0's run through it, and its
// commit() only marks that run done; finish() then appends the parts and
// commits the output. Destroyed unfinished, the output is not written.
class OrderedOutput {
 public:
  OrderedOutput() = default;
  // The writer to give the decoder (DecompressOptions::open_writer) for the
  // output `path`, opened with the options the decoder asks for.
  std::unique_ptr<io::PointWriter> open(const std::string& path, const io::PointWriterOptions& options);
  // Appends each existing part in order, then commits. Returns the points
  // appended.
  std::uint64_t finish(const std::vector<std::string>& parts, const ProgressSink& progress);
  std::uint64_t points_written() const;

 private:
  void check_part_fields(const std::string& part, const std::vector<io::AttributeField>& fields) const;
  void write_as_output(io::PointBlock& block);

  std::optional<io::SourceMetadata> metadata_;  // outlives the decoder's copy
  std::vector<io::AttributeField> attributes_;
  std::shared_ptr<io::PointWriter> output_;
  io::PointBlock relabelled_;
};

}  // namespace sspc::streaming
