#pragma once
// Checks a whole .sspc file without writing anything: the header and index
// (as opening validates them), then every tile's checksum, frame and
// streams, and that its region agrees with the index. Every failing tile is
// listed, not just the first. When the footer or the index is unusable the
// tiles are found by scanning their frames (streaming/salvage.hpp), those
// recovered are checked, and the file fails all the same.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "streaming/decompressor.hpp"

namespace sspc::streaming {

struct ContainerCheck {
  // Header, blobs or index unusable. With the header and blobs sound but
  // the index not, the salvage summary: the tiles it recovered were checked.
  std::string file_problem;
  std::optional<SalvageReport> salvage;  // set when the index was unusable
  std::size_t tiles = 0;
  std::uint64_t seeds = 0;
  std::vector<SkippedTile> bad_tiles;  // ascending tile order
  std::uint64_t direct_points = 0;
  // The distance every input point is guaranteed to be within, when the
  // file was written with one (--max-error); 0 otherwise.
  double error_bound = 0;
  // The distance past which the encoder coded an input point directly (or,
  // without a bound, left it out as an outlier): the parameters' direct
  // error, else their target error; 0 when the parameters were not read.
  double direct_distance = 0;

  bool passed() const { return file_problem.empty() && bad_tiles.empty(); }
};

// Throws only Io for a file that cannot be read at all; everything the
// bytes get wrong is reported in the result.
ContainerCheck check_container(const std::string& path, int threads = 0);

}  // namespace sspc::streaming
