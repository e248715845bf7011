#include "streaming/salvage.hpp"

#include <string>
#include <vector>

#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_streams.hpp"
#include "error/error.hpp"
#include "io/attribute_blob.hpp"
#include "io/container_format.hpp"
#include "io/frame_scanner.hpp"

namespace sspc::streaming {

namespace {

std::string frame_context(const std::string& file, const io::ScannedFrame& frame) {
  return file + ": byte offset " + std::to_string(frame.offset) + ": tile " + std::to_string(frame.tile);
}

// The index entry the frame would have had, once its payload has decoded
// and its attribute section parsed. Throws what the decoders throw. The
// point count the tile owned is not in its frame: 0, unknown.
io::TileIndexEntry accepted_entry(const io::ScannedFrame& frame, const DecodingContext& context,
                                  const std::vector<io::StoredAttribute>& stored, const std::string& file) {
  const std::string where = frame_context(file, frame);
  const engine::TileDecoder decoder(context.params, context.dictionary, frame.payload, where);
  if (!stored.empty()) {
    const auto streams = io::parse_attribute_section(frame.attribute_section, stored, where);
    if (streams.size() != stored.size())
      throw Error(ErrorCode::Corrupted, where + ": " + std::to_string(streams.size()) +
                                            " attribute streams, the file has " + std::to_string(stored.size()) +
                                            " attributes");
  }
  io::TileIndexEntry e;
  e.bbox_min = decoder.header().region_min;
  e.bbox_max = decoder.header().region_max;
  e.offset = frame.offset;
  e.size = frame.size;
  e.seed_count = static_cast<std::uint32_t>(decoder.seed_count());
  e.direct_count = static_cast<std::uint32_t>(decoder.direct_point_count());
  e.checksum = frame.checksum;
  return e;
}

io::FrameScanner scanner_for(const io::ContainerReader& reader, const DecodingContext& context) {
  // Frames before version 6 declare no size: the codec reads it from the
  // payload's head (the parameters say which head layout the tiles have).
  const engine::CodecParameters& params = context.params;
  return io::FrameScanner(
      reader.source(), reader.frames_offset(),
      reader.attributes().empty() ? io::FrameLayout::Plain : io::FrameLayout::WithAttributes,
      [&params](std::span<const std::uint8_t> head, const std::string& where) {
        return engine::tile_payload_size(head, params, where);
      });
}

}  // namespace

std::string salvage_summary(const std::string& file, const SalvageReport& r) {
  std::string s = file + ": the tile index is unusable (" + r.index_problem + "); scanning the frames from byte " +
                  std::to_string(r.frames_begin) + " ";
  std::size_t known = r.tiles;
  for (const LostTiles& l : r.lost) known += l.last - l.first + 1;
  if (r.tiles == 0) {
    s += "recovered no tile";
  } else {
    const std::string span = known == 1 ? "tile 0" : "tiles 0 to " + std::to_string(known - 1);
    s += "recovered " + std::to_string(r.tiles) + (r.tiles == 1 ? " tile" : " tiles") +
         (r.lost.empty() ? " (" + span + ")" : " of " + span) + ", whose frames end at byte " +
         std::to_string(r.frames_end) + " of " + std::to_string(r.file_size);
  }
  for (const LostTiles& l : r.lost)
    s += "; " + (l.first == l.last ? "tile " + std::to_string(l.first) + " is"
                                   : "tiles " + std::to_string(l.first) + " to " + std::to_string(l.last) + " are") +
         " lost, bytes " + std::to_string(l.offset) + " to " + std::to_string(l.end) + " (" + l.reason + ")";
  s += "; the scan stopped there (" + r.stop_reason + "): ";
  s += r.tiles == 0 ? "every tile is lost" : "any tile after tile " + std::to_string(known - 1) + " is lost";
  return s;
}

namespace {

// The tiles the scan has so far, the lost ones marked, as the reader will
// adopt them.
struct ScannedTiles {
  std::vector<io::TileIndexEntry> entries;
  std::vector<std::string> lost;  // a reason per entry, empty when taken
  std::size_t taken = 0;

  void take(io::TileIndexEntry e) {
    entries.push_back(e);
    lost.emplace_back();
    ++taken;
  }
  // Tiles from entries.size() up to `next_tile` (not included), lost to the
  // damage in [offset, end): the first holds its bytes, the others none;
  // each has the file's bounds as its region.
  void lose(std::uint32_t next_tile, std::uint64_t offset, std::uint64_t end, const std::string& reason,
            const io::ContainerHeader& header, SalvageReport& report) {
    report.lost.push_back({static_cast<std::uint32_t>(entries.size()), next_tile - 1, offset, end, reason});
    while (entries.size() < next_tile) {
      io::TileIndexEntry e;
      e.bbox_min = header.bbox_min;
      e.bbox_max = header.bbox_max;
      e.offset = entries.empty() ? offset : entries.back().offset + entries.back().size;
      e.size = end - e.offset;
      entries.push_back(e);
      lost.push_back(reason);
    }
  }
};

// A frame numbered past the tiles the bytes since the last one taken could
// hold (each frame at least its header) carries a damaged number: taken,
// it would mark millions of tiles lost from a few bytes.
void check_numbered_within(const io::ScannedFrame& frame, const ScannedTiles& tiles, std::uint64_t frames_begin) {
  const std::uint64_t gap_start =
      tiles.entries.empty() ? frames_begin : tiles.entries.back().offset + tiles.entries.back().size;
  const std::uint64_t gap = frame.offset > gap_start ? frame.offset - gap_start : 0;
  const std::uint64_t most = tiles.entries.size() + gap / io::kTileFrameHeaderSize;
  if (frame.tile > most)
    throw Error(ErrorCode::Corrupted, "byte offset " + std::to_string(frame.offset) + ": the frame here carries tile number " +
                                          std::to_string(frame.tile) + ", more tiles than the " + std::to_string(gap) +
                                          " bytes before it could hold");
}

}  // namespace

SalvageReport salvage_tiles(io::ContainerReader& reader, const DecodingContext& context) {
  SalvageReport report;
  report.index_problem = reader.index_problem();
  report.frames_begin = report.frames_end = reader.frames_offset();
  report.file_size = reader.file_size();
  std::vector<io::StoredAttribute> stored;
  if (!reader.attributes().empty()) stored = io::parse_attribute_blob(reader.attributes(), reader.name());

  io::FrameScanner scanner = scanner_for(reader, context);
  ScannedTiles tiles;
  std::string damage;           // why the frame at damage_at was not taken
  std::uint64_t damage_at = 0;
  for (;;) {
    std::optional<io::ScannedFrame> frame = scanner.next();
    if (frame) {
      try {
        check_numbered_within(*frame, tiles, report.frames_begin);
        const io::TileIndexEntry e = accepted_entry(*frame, context, stored, reader.name());
        if (!damage.empty()) tiles.lose(frame->tile, damage_at, frame->offset, damage, reader.header(), report);
        damage.clear();
        tiles.take(e);
        report.frames_end = frame->offset + frame->size;
        continue;
      } catch (const Error& e) {
        if (e.code() == ErrorCode::Io) throw;
        if (damage.empty()) damage = e.what(), damage_at = frame->offset;
      }
    } else if (damage.empty()) {
      damage = scanner.stop_reason();
      damage_at = scanner.position();
    }
    // Past the damage: frames follow each other with no gaps, so the tile
    // whose frame should have started at damage_at is lost, and the scan
    // goes on at the next frame numbered after it.
    const std::uint64_t from = (frame ? frame->offset : scanner.position()) + 1;
    if (!scanner.resync(from, static_cast<std::uint32_t>(tiles.entries.size() + 1))) break;
  }
  report.stop_reason = damage;
  report.tiles = tiles.taken;
  reader.adopt_scanned_tiles(std::move(tiles.entries), std::move(tiles.lost));
  return report;
}

}  // namespace sspc::streaming
