#include "streaming/salvage.hpp"

#include <vector>

#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_streams.hpp"
#include "error/error.hpp"
#include "io/attribute_blob.hpp"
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
  if (r.tiles == 0) {
    s += "recovered no tile";
  } else {
    s += "recovered " + std::to_string(r.tiles) + (r.tiles == 1 ? " tile (tile 0" : " tiles (tiles 0 to ") +
         (r.tiles == 1 ? "" : std::to_string(r.tiles - 1)) + "), whose frames end at byte " +
         std::to_string(r.frames_end) + " of " + std::to_string(r.file_size);
  }
  s += "; the scan stopped there (" + r.stop_reason + "): ";
  s += r.tiles == 0 ? "every tile is lost" : "any tile after tile " + std::to_string(r.tiles - 1) + " is lost";
  return s;
}

SalvageReport salvage_tiles(io::ContainerReader& reader, const DecodingContext& context) {
  SalvageReport report;
  report.index_problem = reader.index_problem();
  report.frames_begin = report.frames_end = reader.frames_offset();
  report.file_size = reader.file_size();
  std::vector<io::StoredAttribute> stored;
  if (!reader.attributes().empty()) stored = io::parse_attribute_blob(reader.attributes(), reader.name());

  io::FrameScanner scanner = scanner_for(reader, context);
  std::vector<io::TileIndexEntry> tiles;
  while (const std::optional<io::ScannedFrame> frame = scanner.next()) {
    try {
      tiles.push_back(accepted_entry(*frame, context, stored, reader.name()));
    } catch (const Error& e) {
      if (e.code() == ErrorCode::Io) throw;
      report.stop_reason = e.what();
      break;
    }
    report.frames_end = frame->offset + frame->size;
  }
  if (report.stop_reason.empty()) report.stop_reason = scanner.stop_reason();
  report.tiles = tiles.size();
  reader.adopt_scanned_tiles(std::move(tiles));
  return report;
}

}  // namespace sspc::streaming
