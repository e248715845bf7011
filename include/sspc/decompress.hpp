#pragma once
// Decompression: an .sspc file, or its bytes, to a point file or to points
// in memory, whole or a part of it.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sspc/error.hpp"
#include "sspc/points.hpp"
#include "sspc/progress.hpp"

namespace sspc {

// The command line's `sspc decompress` options.
struct DecodeRequest {
  std::optional<Box> box;                       // only the points inside (reads only the tiles it meets)
  std::optional<std::vector<std::size_t>> tiles;  // only these tiles
  // Which attributes to give back: all (unset), none (empty: no attribute
  // byte is read), or these names.
  std::optional<std::vector<std::string>> attributes;
  // Another density (docs/library.md, "Decoding at another density"): the
  // output's median spacing in the measure of the input's own, which the
  // file stores (`--spacing`: every region keeps (input spacing / S)² of its
  // points), or one density everywhere (`--points-per-unit-area`, a lattice
  // of step 1 / √D); one or neither, positive and finite (else
  // InvalidArgument). Unset: the density the encoder stored. A tile gives
  // the same points whichever others are decoded; attributes are those of
  // the nearest stored-density point.
  std::optional<double> spacing;
  std::optional<double> points_per_unit_area;
  bool skip_corrupt = false;  // decode the tiles that pass their checks, leave out the others
  int threads = 0;            // 0: all cores
  ProgressCallback progress;  // may be empty
};

struct DecodeSummary {
  std::uint64_t points = 0;
  std::uint64_t tiles = 0;  // decoded
  std::uint64_t tiles_in_file = 0;
  std::uint64_t bytes_read = 0;          // tile frames read
  std::vector<std::size_t> skipped_tiles;  // failed their checks (skip_corrupt)
  double seconds = 0;
};

// To a point file, its format from its extension. Exactly `sspc decompress
// input -o output -f` with the same options: an existing output is
// replaced, once the new one is complete.
DecodeSummary decompress_file(const std::string& input, const std::string& output,
                              const DecodeRequest& request = {});

// To memory: the points the command line writes, in the same order, as
// doubles. (A file the command line writes in floats holds these rounded to
// float; one in LAS, rounded to its scale.)
PointCloud decompress(const std::string& input, const DecodeRequest& request = {},
                      DecodeSummary* summary = nullptr);
// From the bytes of an .sspc file, spooled to a scratch file under
// $TMPDIR (else /tmp) for the reader's positioned reads, removed before
// returning.
PointCloud decompress(std::span<const std::uint8_t> container, const DecodeRequest& request = {},
                      DecodeSummary* summary = nullptr);

}  // namespace sspc
