#pragma once
// Opens a .sspc container: reads and validates the header, the blobs, the
// footer and the tile index, and nothing else; tile frames are read on
// demand with positioned reads, so one reader may serve several threads.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/container_format.hpp"

namespace sspc::io {

class ContainerReader {
 public:
  // Throws sspc::Error naming the file and the byte offset or tile:
  // Io (cannot open), Truncated, Corrupted, ChecksumMismatch,
  // VersionUnsupported, LimitExceeded, as docs/format.md lists them.
  static ContainerReader open_file(const std::string& path);
  static ContainerReader from_bytes(std::vector<std::uint8_t> bytes,
                                    std::string name = "<memory>");
  static ContainerReader from_source(std::shared_ptr<const ByteSource> source);
  // As open_file, except that a footer or tile index that cannot be used
  // (cut off, damaged, failing its checksum or its structural checks) is
  // not an error: the reader then has no tiles and index_problem() says
  // why, so that the frames can be found by scanning (io/frame_scanner.hpp)
  // and handed over with adopt_scanned_tiles(). A header or blob problem
  // still throws, and so does a file too short for the header and blobs.
  static ContainerReader open_file_tolerating_index(const std::string& path);
  static ContainerReader from_source_tolerating_index(std::shared_ptr<const ByteSource> source);

  const ContainerHeader& header() const { return header_; }
  std::span<const std::uint8_t> parameters() const { return parameters_; }
  std::span<const std::uint8_t> dictionary() const { return dictionary_; }
  // The input's source metadata blob (io/source_metadata.hpp); may be empty.
  std::span<const std::uint8_t> metadata() const { return metadata_; }
  // The attribute blob (version 6); empty for a file without attributes.
  std::span<const std::uint8_t> attributes() const { return attributes_; }
  std::size_t tile_count() const { return tiles_.size(); }
  // Throws InvalidArgument when i >= tile_count().
  const TileIndexEntry& tile(std::size_t i) const;
  // Reads frame i and returns its payload. Throws ChecksumMismatch when the
  // frame disagrees with its index checksum, Corrupted for a wrong frame
  // magic or tile number, Truncated when the file has shrunk.
  std::vector<std::uint8_t> read_tile_payload(std::size_t i) const;
  // Up to `max_bytes` first bytes of payload i, without the checksum check
  // (a summary reads the head of a tile, not the whole frame).
  std::vector<std::uint8_t> read_tile_payload_head(std::size_t i, std::size_t max_bytes) const;
  // The attribute section of frame i (version 6: the bytes after the
  // payload, less their trailing XXH64, which is checked): empty in a file
  // without attributes. Reads none of the payload. Throws
  // ChecksumMismatch, Corrupted when the frame's payload size leaves no
  // room for the checksum, Truncated when the file has shrunk.
  std::vector<std::uint8_t> read_tile_attribute_section(std::size_t i) const;
  // The first bytes of that section (at most max_bytes) and its whole size,
  // without the checksum: enough for its head (io::parse_attribute_section_head),
  // with none of its streams read or checked. Empty and 0 without attributes.
  std::vector<std::uint8_t> read_tile_attribute_section_head(std::size_t i, std::size_t max_bytes,
                                                             std::uint64_t& section_size) const;

  // Why the footer or the index could not be used; empty when they were
  // read (always, unless opened tolerating them).
  const std::string& index_problem() const { return index_problem_; }
  // Where the first frame starts: the end of the header and blobs.
  std::uint64_t frames_offset() const { return data_offset_; }
  const ByteSource& source() const { return *source_; }
  // Gives a reader whose index was unusable the tiles found by scanning
  // their frames, in the place of index entries: contiguous from
  // frames_offset(), in tile order, within the file, each with the
  // checksum the index would hold (ScannedFrame::checksum) and its region
  // from its tile header. A tile whose frame was damaged, known only
  // because a later frame carries a higher number, is lost: `lost` (empty,
  // or one entry per tile) holds why, its entry the damaged bytes (possibly
  // none) and the file's bounds as its region, and reading it throws
  // Corrupted with that reason. Throws InvalidArgument when the index was
  // read or the entries break those rules.
  void adopt_scanned_tiles(std::vector<TileIndexEntry> tiles, std::vector<std::string> lost = {});
  // Why tile i was lost in a salvage; empty for a tile that can be read.
  const std::string& lost_reason(std::size_t i) const;

  std::uint64_t file_size() const { return file_size_; }
  std::uint32_t version() const { return version_; }
  const std::string& name() const { return source_->name(); }

 private:
  ContainerReader(std::shared_ptr<const ByteSource> source, bool tolerate_index);

  void read_header(std::uint64_t footer_room);
  void read_footer_and_index();
  void check_frames(std::uint64_t index_offset) const;
  std::size_t frame_header_size() const;
  // Frame i's payload size: from its header in version 6, else the frame
  // size less the header. Checked against the frame.
  std::uint64_t payload_size(std::size_t i) const;
  [[noreturn]] void fail(ErrorCode code, std::uint64_t offset,
                         const std::string& what) const;

  std::shared_ptr<const ByteSource> source_;
  std::uint64_t file_size_ = 0;
  std::uint32_t version_ = 0;
  ContainerHeader header_;
  std::vector<std::uint8_t> attributes_;
  std::vector<std::uint8_t> parameters_;
  std::vector<std::uint8_t> dictionary_;
  std::vector<std::uint8_t> metadata_;
  std::uint64_t data_offset_ = 0;  // first byte after the blobs
  std::vector<TileIndexEntry> tiles_;
  std::vector<std::string> lost_;  // empty, or a reason (maybe empty) per tile
  std::string index_problem_;
};

}  // namespace sspc::io
