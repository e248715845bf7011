#pragma once
// Salvage of a container whose tile index is unusable: a file cut short
// (the index and the footer are its last bytes), or whose footer or index
// is damaged or fails its checksum. Every frame carries its magic and tile
// number, and its extent follows from its own bytes, so the frames are
// found by scanning from the end of the blobs (io/frame_scanner.hpp, with
// the codec measuring payloads that declare no size), and each is taken
// only when it decodes fully. A salvaged file is a damaged file even when
// every frame came back: nothing says how many tiles it had.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/container_reader.hpp"
#include "streaming/tile_reading.hpp"

namespace sspc::streaming {

// Tiles first to last whose frames were damaged: the scan found a later
// frame at `end`, past the damage that starts at `offset`.
struct LostTiles {
  std::uint32_t first = 0;
  std::uint32_t last = 0;
  std::uint64_t offset = 0;
  std::uint64_t end = 0;
  std::string reason;  // why the first of them was not taken
};

struct SalvageReport {
  std::string index_problem;     // why the footer or the tile index could not be used
  std::size_t tiles = 0;         // recovered: tiles 0 to tiles + lost ones - 1, but the lost
  std::vector<LostTiles> lost;   // in tile order, between recovered tiles
  std::uint64_t frames_begin = 0;  // where the frames start (the end of the blobs)
  std::uint64_t frames_end = 0;  // where the last recovered frame ends (frames_begin with none)
  std::uint64_t file_size = 0;
  std::string stop_reason;       // why the scan took no further frame
};

// What came back and what was lost, in one message naming the file.
std::string salvage_summary(const std::string& file, const SalvageReport& report);

// Scans the frames of `reader`, which was opened tolerating its index and
// has an index_problem(): from the end of the blobs, frame after frame,
// each accepted only when its framing is whole and its payload decodes
// fully (every stream consumed exactly, the tile header valid; version 6:
// the attribute section matches its XXH64 and its stream table fits the
// attribute blob). Past a frame that does not pass, the scan looks for the
// next frame magic with a higher tile number and goes on from there: the
// tiles between are lost, and so is whatever follows the last frame taken.
// The reader then holds the accepted tiles in place of its index, their
// regions from their tile headers, and the lost ones marked as such.
// Throws only Io, and what the attribute blob's parser throws.
SalvageReport salvage_tiles(io::ContainerReader& reader, const DecodingContext& context);

}  // namespace sspc::streaming
