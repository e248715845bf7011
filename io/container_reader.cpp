#include "io/container_reader.hpp"

#include <algorithm>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/checksum.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kIndexChunkEntries = 4096;

// Fuzzing builds (the libFuzzer convention) skip the checksum comparisons so
// that mutated inputs reach the structural checks behind them.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
constexpr bool kCompareChecksums = false;
#else
constexpr bool kCompareChecksums = true;
#endif

std::string hex(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  for (int shift = 60; shift >= 0; shift -= 4) s += kDigits[(v >> shift) & 15];
  return s;
}

}  // namespace

ContainerReader ContainerReader::open_file(const std::string& path) {
  return ContainerReader(open_file_source(path), false);
}

ContainerReader ContainerReader::from_bytes(std::vector<std::uint8_t> bytes,
                                            std::string name) {
  return ContainerReader(memory_source(std::move(bytes), std::move(name)), false);
}

ContainerReader ContainerReader::from_source(
    std::shared_ptr<const ByteSource> source) {
  return ContainerReader(std::move(source), false);
}

ContainerReader ContainerReader::open_file_tolerating_index(const std::string& path) {
  return ContainerReader(open_file_source(path), true);
}

ContainerReader ContainerReader::from_source_tolerating_index(std::shared_ptr<const ByteSource> source) {
  return ContainerReader(std::move(source), true);
}

ContainerReader::ContainerReader(std::shared_ptr<const ByteSource> source, bool tolerate_index)
    : source_(std::move(source)), file_size_(source_->size()) {
  // A reader tolerating a lost index needs the header and blobs only: the
  // footer may be what was cut off.
  const std::uint64_t footer_room = tolerate_index ? 0 : kFooterSize;
  if (file_size_ < kFileHeaderSize + footer_room) {
    fail(ErrorCode::Truncated, 0,
         std::to_string(file_size_) + " bytes, too short for the " +
             std::to_string(kFileHeaderSize) + "-byte header" +
             (tolerate_index ? std::string() : " and the " + std::to_string(kFooterSize) + "-byte footer"));
  }
  read_header(footer_room);
  if (!tolerate_index) {
    read_footer_and_index();
    return;
  }
  try {
    if (file_size_ < data_offset_ + kFooterSize)
      fail(ErrorCode::Truncated, data_offset_, "no room for the footer after the header and blobs");
    read_footer_and_index();
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    tiles_.clear();
    index_problem_ = e.what();
  }
}

void ContainerReader::fail(ErrorCode code, std::uint64_t offset,
                           const std::string& what) const {
  throw Error(code, source_->name() + ": byte offset " + std::to_string(offset) +
                        ": " + what);
}

void ContainerReader::read_header(std::uint64_t footer_room) {
  std::array<std::uint8_t, kFileHeaderSize> bytes{};
  read_exact_at(*source_, 0, bytes, "file header");
  const FileHeaderFields f = decode_file_header(bytes);
  if (f.magic != kContainerMagic) fail(ErrorCode::Corrupted, 0, "not an sspc container (bad magic)");
  if (f.version < kOldestReadableVersion || f.version > kContainerVersion) {
    fail(ErrorCode::VersionUnsupported, 8,
         "format version " + std::to_string(f.version) + ", this reader knows " +
             std::to_string(kOldestReadableVersion) + " to " + std::to_string(kContainerVersion));
  }
  version_ = f.version;
  if (f.parameters_size > kMaxParametersSize) {
    fail(ErrorCode::LimitExceeded, 104,
         "parameters blob of " + std::to_string(f.parameters_size) +
             " bytes, over the limit of " + std::to_string(kMaxParametersSize));
  }
  if (f.dictionary_size > kMaxDictionarySize) {
    fail(ErrorCode::LimitExceeded, 108,
         "dictionary blob of " + std::to_string(f.dictionary_size) +
             " bytes, over the limit of " + std::to_string(kMaxDictionarySize));
  }
  if (f.metadata_size > kMaxMetadataSize) {
    fail(ErrorCode::LimitExceeded, 112,
         "metadata blob of " + std::to_string(f.metadata_size) +
             " bytes, over the limit of " + std::to_string(kMaxMetadataSize));
  }
  const std::uint32_t attribute_size = f.version >= kFirstAttributeVersion ? f.reserved : 0;
  if (attribute_size > kMaxAttributeBlobSize) {
    fail(ErrorCode::LimitExceeded, 116,
         "attribute blob of " + std::to_string(attribute_size) + " bytes, over the limit of " +
             std::to_string(kMaxAttributeBlobSize));
  }
  data_offset_ = kFileHeaderSize + std::uint64_t{f.parameters_size} + f.dictionary_size + f.metadata_size +
                 attribute_size;
  if (data_offset_ + footer_room > file_size_) {
    fail(ErrorCode::Truncated, kFileHeaderSize,
         "header declares blobs of " + std::to_string(f.parameters_size) + " + " +
             std::to_string(f.dictionary_size) + " + " + std::to_string(f.metadata_size) +
             " bytes, the file has " + std::to_string(file_size_) + " bytes in all");
  }
  parameters_.resize(f.parameters_size);
  dictionary_.resize(f.dictionary_size);
  metadata_.resize(f.metadata_size);
  read_exact_at(*source_, kFileHeaderSize, parameters_, "parameters blob");
  read_exact_at(*source_, kFileHeaderSize + f.parameters_size, dictionary_, "dictionary blob");
  read_exact_at(*source_, kFileHeaderSize + f.parameters_size + f.dictionary_size, metadata_,
                "metadata blob");
  attributes_.resize(attribute_size);
  read_exact_at(*source_, kFileHeaderSize + std::uint64_t{f.parameters_size} + f.dictionary_size + f.metadata_size,
                attributes_, "attribute blob");
  const std::uint64_t actual = file_header_checksum(bytes, parameters_, dictionary_, metadata_, attributes_);
  if (kCompareChecksums && actual != f.checksum) {
    fail(ErrorCode::ChecksumMismatch, kHeaderChecksumOffset,
         "header checksum " + hex(f.checksum) + ", the bytes give " + hex(actual));
  }
  if (f.flags != 0) {
    fail(ErrorCode::Corrupted, 12, "reserved flag bits set: " + hex(f.flags));
  }
  if (f.version < kFirstAttributeVersion && f.reserved != 0) {
    fail(ErrorCode::Corrupted, 116, "reserved header field set: " + hex(f.reserved));
  }
  if (f.version >= kFirstAttributeVersion && attribute_size == 0) {
    fail(ErrorCode::Corrupted, 116, "a version 6 file without an attribute blob");
  }
  const std::string problem = container_header_problem(f.header);
  if (!problem.empty()) fail(ErrorCode::Corrupted, 16, "header " + problem);
  header_ = f.header;
}

void ContainerReader::read_footer_and_index() {
  const std::uint64_t footer_offset = file_size_ - kFooterSize;
  std::array<std::uint8_t, kFooterSize> bytes{};
  read_exact_at(*source_, footer_offset, bytes, "footer");
  const FooterFields f = decode_footer(bytes);
  if (f.magic != kFooterMagic) {
    fail(ErrorCode::Corrupted, footer_offset + 28,
         "no footer magic \"SSPE\" at the end (the file may be cut short)");
  }
  if (f.reserved != 0) fail(ErrorCode::Corrupted, footer_offset + 24, "reserved footer field set");
  if (f.tile_count > kMaxTileCount) {
    fail(ErrorCode::LimitExceeded, footer_offset + 8,
         std::to_string(f.tile_count) + " tiles, over the limit of " +
             std::to_string(kMaxTileCount));
  }
  if (f.index_offset < data_offset_) {
    fail(ErrorCode::Corrupted, footer_offset,
         "tile index offset " + std::to_string(f.index_offset) +
             " overlaps the header and blobs, which end at " +
             std::to_string(data_offset_));
  }
  const std::uint64_t index_size = f.tile_count * kTileIndexEntrySize;
  if (f.index_offset > footer_offset || index_size > footer_offset - f.index_offset) {
    fail(ErrorCode::Truncated, footer_offset,
         "tile index of " + std::to_string(f.tile_count) + " entries at offset " +
             std::to_string(f.index_offset) + " runs past the end of the file");
  }
  if (f.index_offset + index_size != footer_offset) {
    fail(ErrorCode::Corrupted, footer_offset,
         "tile index ends at " + std::to_string(f.index_offset + index_size) +
             ", not at the footer (" + std::to_string(footer_offset) + ")");
  }
  // The index is checked in chunks: its size is proven by the file size,
  // but it need not be held twice.
  tiles_.reserve(f.tile_count);
  Xxh64 hash;
  std::vector<std::uint8_t> chunk;
  for (std::uint64_t first = 0; first < f.tile_count; first += kIndexChunkEntries) {
    const std::size_t n = static_cast<std::size_t>(
        std::min<std::uint64_t>(kIndexChunkEntries, f.tile_count - first));
    chunk.resize(n * kTileIndexEntrySize);
    read_exact_at(*source_, f.index_offset + first * kTileIndexEntrySize, chunk,
                  "tile index");
    hash.update(chunk);
    for (std::size_t i = 0; i < n; ++i) {
      tiles_.push_back(decode_tile_index_entry(std::span<const std::uint8_t, kTileIndexEntrySize>(
          chunk.data() + i * kTileIndexEntrySize, kTileIndexEntrySize)));
    }
  }
  if (kCompareChecksums && hash.digest() != f.index_checksum) {
    fail(ErrorCode::ChecksumMismatch, footer_offset + 16,
         "tile index checksum " + hex(f.index_checksum) + ", the bytes give " +
             hex(hash.digest()));
  }
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const std::uint32_t direct = tiles_[i].direct_count;
    if (version_ < 3 && direct != 0) {
      fail(ErrorCode::Corrupted, f.index_offset + i * kTileIndexEntrySize + 76,
           "tile " + std::to_string(i) + ": reserved index field set");
    }
    if (direct > tiles_[i].point_count) {
      fail(ErrorCode::Corrupted, f.index_offset + i * kTileIndexEntrySize + 76,
           "tile " + std::to_string(i) + ": " + std::to_string(direct) +
               " direct points, more than its " + std::to_string(tiles_[i].point_count) + " points");
    }
  }
  check_frames(f.index_offset);
}

void ContainerReader::check_frames(std::uint64_t index_offset) const {
  // Frames are contiguous, in tile order, from the end of the dictionary to
  // the start of the index: every byte of the file belongs to one part.
  std::uint64_t expected = data_offset_;
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const TileIndexEntry& t = tiles_[i];
    const std::uint64_t at = index_offset + i * kTileIndexEntrySize;
    const std::string tile = "tile " + std::to_string(i) + ": ";
    const std::string problem = bbox_problem(t.bbox_min, t.bbox_max);
    if (!problem.empty()) fail(ErrorCode::Corrupted, at, tile + problem);
    if (t.point_count > kMaxTilePointCount) {
      fail(ErrorCode::LimitExceeded, at + 64,
           tile + std::to_string(t.point_count) + " points, over the limit of " +
               std::to_string(kMaxTilePointCount));
    }
    const std::uint64_t least = frame_header_size() + (attributes_.empty() ? 0 : 8);
    if (t.size < least) {
      fail(ErrorCode::Corrupted, at + 56,
           tile + "frame size " + std::to_string(t.size) + " is below " + std::to_string(least));
    }
    if (t.offset > file_size_ || t.size > file_size_ - t.offset) {
      fail(ErrorCode::Truncated, at + 48,
           tile + "frame at " + std::to_string(t.offset) + " of " +
               std::to_string(t.size) + " bytes runs past the end of the file (" +
               std::to_string(file_size_) + " bytes)");
    }
    if (t.offset < expected) {
      fail(ErrorCode::Corrupted, at + 48,
           tile + "frame at " + std::to_string(t.offset) + " overlaps " +
               (i == 0 ? std::string("the header and blobs") : "tile " + std::to_string(i - 1)) +
               ", which end at " + std::to_string(expected));
    }
    if (t.offset > expected) {
      fail(ErrorCode::Corrupted, at + 48,
           tile + "frame at " + std::to_string(t.offset) + " leaves a gap after " +
               std::to_string(expected));
    }
    expected = t.offset + t.size;
    if (expected > index_offset) {
      fail(ErrorCode::Corrupted, at + 56,
           tile + "frame ends at " + std::to_string(expected) +
               ", inside the tile index at " + std::to_string(index_offset));
    }
  }
  if (expected != index_offset) {
    fail(ErrorCode::Corrupted, index_offset,
         "tile index starts at " + std::to_string(index_offset) +
             ", the last frame ends at " + std::to_string(expected));
  }
}

void ContainerReader::adopt_scanned_tiles(std::vector<TileIndexEntry> tiles, std::vector<std::string> lost) {
  const auto refuse = [&](const std::string& what) {
    throw Error(ErrorCode::InvalidArgument, source_->name() + ": scanned tiles refused: " + what);
  };
  if (index_problem_.empty()) refuse("the file's own index was read");
  if (!lost.empty() && lost.size() != tiles.size()) refuse("a lost mark for some tiles only");
  std::uint64_t expected = data_offset_;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const TileIndexEntry& t = tiles[i];
    const bool whole = lost.empty() || lost[i].empty();
    if (t.offset != expected || (whole && t.size < frame_header_size()) || t.size > file_size_ - t.offset)
      refuse("tile " + std::to_string(i) + " does not start where the frames before it end, or leaves the file");
    if (!bbox_problem(t.bbox_min, t.bbox_max).empty()) refuse("tile " + std::to_string(i) + ": a bad region");
    expected = t.offset + t.size;
  }
  tiles_ = std::move(tiles);
  lost_ = std::move(lost);
}

const std::string& ContainerReader::lost_reason(std::size_t i) const {
  static const std::string kReadable;
  tile(i);  // the range check
  return lost_.empty() ? kReadable : lost_[i];
}

const TileIndexEntry& ContainerReader::tile(std::size_t i) const {
  if (i >= tiles_.size()) {
    throw Error(ErrorCode::InvalidArgument,
                source_->name() + ": tile " + std::to_string(i) + " requested, the file has " +
                    std::to_string(tiles_.size()));
  }
  return tiles_[i];
}

std::size_t ContainerReader::frame_header_size() const {
  return attributes_.empty() ? kTileFrameHeaderSize : kAttributeFrameHeaderSize;
}

std::uint64_t ContainerReader::payload_size(std::size_t i) const {
  const TileIndexEntry& t = tile(i);
  // Every read of a frame starts here, so a lost tile is refused once.
  // The reason names the file, the byte offset and the tile already.
  if (!lost_reason(i).empty()) throw Error(ErrorCode::Corrupted, "lost in the salvage: " + lost_reason(i));
  if (attributes_.empty()) return t.size - kTileFrameHeaderSize;
  std::array<std::uint8_t, 4> size{};
  read_exact_at(*source_, t.offset + kTileFrameHeaderSize, size, "tile payload size");
  const std::uint64_t g = load_le<std::uint32_t>(size.data());
  if (g > t.size - kAttributeFrameHeaderSize - 8) {
    fail(ErrorCode::Corrupted, t.offset + kTileFrameHeaderSize,
         "tile " + std::to_string(i) + ": payload of " + std::to_string(g) + " bytes does not fit its frame of " +
             std::to_string(t.size) + " bytes with an attribute section");
  }
  return g;
}

std::vector<std::uint8_t> ContainerReader::read_tile_attribute_section(std::size_t i) const {
  if (attributes_.empty()) return {};
  const TileIndexEntry& t = tile(i);
  const std::uint64_t g = payload_size(i);
  const std::uint64_t start = t.offset + kAttributeFrameHeaderSize + g;
  std::vector<std::uint8_t> section(static_cast<std::size_t>(t.size - kAttributeFrameHeaderSize - g));
  read_exact_at(*source_, start, section, "tile attribute section");
  const std::uint64_t stored = load_le<std::uint64_t>(section.data() + section.size() - 8);
  section.resize(section.size() - 8);
  if (kCompareChecksums && xxh64(section) != stored) {
    fail(ErrorCode::ChecksumMismatch, start + section.size(),
         "tile " + std::to_string(i) + ": attribute section checksum " + hex(stored) + ", the bytes give " +
             hex(xxh64(section)));
  }
  return section;
}

std::vector<std::uint8_t> ContainerReader::read_tile_attribute_section_head(std::size_t i, std::size_t max_bytes,
                                                                            std::uint64_t& section_size) const {
  section_size = 0;
  if (attributes_.empty()) return {};
  const TileIndexEntry& t = tile(i);
  const std::uint64_t g = payload_size(i);
  section_size = t.size - kAttributeFrameHeaderSize - g - 8;
  std::vector<std::uint8_t> head(static_cast<std::size_t>(std::min<std::uint64_t>(section_size, max_bytes)));
  read_exact_at(*source_, t.offset + kAttributeFrameHeaderSize + g, head, "tile attribute section");
  return head;
}

std::vector<std::uint8_t> ContainerReader::read_tile_payload(std::size_t i) const {
  const TileIndexEntry& t = tile(i);
  std::vector<std::uint8_t> frame(frame_header_size());
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(payload_size(i)));
  read_exact_at(*source_, t.offset, frame, "tile frame header");
  read_exact_at(*source_, t.offset + frame.size(), payload, "tile payload");
  Xxh64 hash;
  hash.update(frame);
  hash.update(payload);
  const std::string tile = "tile " + std::to_string(i) + ": ";
  if (kCompareChecksums && hash.digest() != t.checksum) {
    fail(ErrorCode::ChecksumMismatch, t.offset,
         tile + "frame checksum " + hex(t.checksum) + ", the bytes give " +
             hex(hash.digest()));
  }
  std::array<std::uint8_t, kTileFrameHeaderSize> expected{};
  encode_tile_frame_header(static_cast<std::uint32_t>(i), expected);
  if (!std::equal(frame.begin(), frame.begin() + 4, expected.begin())) {
    fail(ErrorCode::Corrupted, t.offset, tile + "frame magic is not \"STIL\"");
  }
  if (!std::equal(frame.begin() + 4, frame.begin() + 8, expected.begin() + 4)) {
    fail(ErrorCode::Corrupted, t.offset + 4,
         tile + "frame carries tile number " +
             std::to_string(load_le<std::uint32_t>(frame.data() + 4)));
  }
  return payload;
}

std::vector<std::uint8_t> ContainerReader::read_tile_payload_head(std::size_t i,
                                                                  std::size_t max_bytes) const {
  const TileIndexEntry& t = tile(i);
  std::vector<std::uint8_t> head(
      static_cast<std::size_t>(std::min<std::uint64_t>(max_bytes, payload_size(i))));
  read_exact_at(*source_, t.offset + frame_header_size(), head, "tile payload");
  return head;
}

}  // namespace sspc::io
