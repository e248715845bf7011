#pragma once
// The output file of an MPI compression job (streaming/mpi_compression.hpp):
// rank 0's partial file, and the collective MPI-IO write of every rank's
// frames into it. MPI builds only.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/container_format.hpp"

namespace sspc::streaming {

// A rank's frames, in container order, with their index entries.
struct RankFrames {
  std::vector<std::uint8_t> bytes;
  std::vector<io::TileIndexEntry> entries;
};

// "<output>.partial-<pid>" of rank 0, listed in io::TemporaryPaths so that
// SIGINT or SIGTERM (which the launcher sends every rank when one dies)
// removes it; removed unless published. Throws Io when it cannot be made.
class PartialOutput {
 public:
  explicit PartialOutput(std::string output);
  ~PartialOutput();
  PartialOutput(const PartialOutput&) = delete;
  PartialOutput& operator=(const PartialOutput&) = delete;

  const std::string& path() const { return path_; }
  // Renames it onto the output. Throws Io.
  void publish();

 private:
  void remove_stale() const;

  std::string output_;
  std::string path_;
  bool published_ = false;
};

// Collective: writes every rank's frames at `offset`, and rank 0's `head`
// at 0 and `tail` at `tail_offset` (empty on the other ranks), into `path`
// through MPI-IO. Returns the first failure of this rank, if any; every
// rank takes part in every collective call whatever fails.
std::optional<std::string> write_collectively(const std::string& path, const RankFrames& mine, std::uint64_t offset,
                                              const std::vector<std::uint8_t>& head,
                                              const std::vector<std::uint8_t>& tail, std::uint64_t tail_offset);

}  // namespace sspc::streaming
