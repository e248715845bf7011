#include "io/frame_scanner.hpp"

#include <algorithm>
#include <array>

#include "io/byte_order.hpp"
#include "io/checksum.hpp"
#include "io/container_format.hpp"

namespace sspc::io {
namespace {

// A payload head is a few hundred bytes at most but for kept points in many
// windows; the measure is given this much first, then twice as much until
// it has what it needs or the file ends.
constexpr std::size_t kFirstHeadBytes = 4096;
constexpr std::size_t kSectionEntryBytes = 7;  // u16 attribute, u8 step exponent, u32 size
// A resync reads the file forward in windows of this size, each overlapping
// the one before by a frame header less a byte, so no magic and number are
// missed at a window's edge.
constexpr std::size_t kResyncWindowBytes = std::size_t{1} << 16;

std::string tile_name(std::uint32_t tile) { return "tile " + std::to_string(tile) + ": "; }

}  // namespace

FrameScanner::FrameScanner(const ByteSource& source, std::uint64_t first_frame, FrameLayout layout,
                           PayloadMeasure measure)
    : source_(source), layout_(layout), measure_(std::move(measure)), position_(first_frame) {}

void FrameScanner::fail(ErrorCode code, std::uint64_t offset, const std::string& what) const {
  throw Error(code, source_.name() + ": byte offset " + std::to_string(offset) + ": " + tile_name(next_tile_) + what);
}

std::optional<ScannedFrame> FrameScanner::next() {
  if (!stop_reason_.empty()) return std::nullopt;
  try {
    ScannedFrame frame = read_frame();
    position_ += frame.size;
    ++next_tile_;
    return frame;
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    stop_reason_ = e.what();
    return std::nullopt;
  }
}

bool FrameScanner::resync(std::uint64_t from, std::uint32_t least_tile) {
  const std::uint64_t file_size = source_.size();
  std::vector<std::uint8_t> window(kResyncWindowBytes);
  for (std::uint64_t at = from; at + kTileFrameHeaderSize <= file_size;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(window.size(), file_size - at));
    read_exact_at(source_, at, std::span(window).first(n), "tile frames, searching for the next frame");
    for (std::size_t i = 0; i + kTileFrameHeaderSize <= n; ++i) {
      if (!std::equal(kTileFrameMagic.begin(), kTileFrameMagic.end(), window.begin() + static_cast<std::ptrdiff_t>(i)))
        continue;
      const std::uint32_t number = load_le<std::uint32_t>(window.data() + i + 4);
      if (number < least_tile || number >= kMaxTileCount) continue;
      position_ = at + i;
      next_tile_ = number;
      stop_reason_.clear();
      return true;
    }
    if (n < window.size()) break;
    at += n - (kTileFrameHeaderSize - 1);
  }
  return false;
}

ScannedFrame FrameScanner::read_frame() const {
  const std::uint64_t file_size = source_.size();
  const std::uint64_t available = file_size > position_ ? file_size - position_ : 0;
  if (available == 0) fail(ErrorCode::Truncated, position_, "no frame: the file ends here");
  if (next_tile_ >= kMaxTileCount) fail(ErrorCode::LimitExceeded, position_, "past the limit of tiles in a file");
  const bool sized = layout_ == FrameLayout::WithAttributes;
  const std::size_t header_size = sized ? kAttributeFrameHeaderSize : kTileFrameHeaderSize;
  if (available < header_size)
    fail(ErrorCode::Truncated, position_, "frame header cut short by the end of the file");
  std::array<std::uint8_t, kAttributeFrameHeaderSize> header{};
  read_exact_at(source_, position_, std::span(header).first(header_size), "tile frame header");
  if (!std::equal(kTileFrameMagic.begin(), kTileFrameMagic.end(), header.begin()))
    fail(ErrorCode::Corrupted, position_, "no frame magic \"STIL\" (the tile index, or damaged bytes)");
  const std::uint32_t number = load_le<std::uint32_t>(header.data() + 4);
  if (number != next_tile_)
    fail(ErrorCode::Corrupted, position_ + 4, "the frame here carries tile number " + std::to_string(number));

  const std::uint64_t g = sized ? load_le<std::uint32_t>(header.data() + 8)
                                : measured_payload_size(position_ + header_size, available - header_size);
  if (g > available - header_size)
    fail(ErrorCode::Truncated, position_ + header_size,
         "payload of " + std::to_string(g) + " bytes runs past the end of the file (" + std::to_string(file_size) +
             " bytes)");
  ScannedFrame frame;
  frame.tile = next_tile_;
  frame.offset = position_;
  frame.payload.resize(static_cast<std::size_t>(g));
  read_exact_at(source_, position_ + header_size, frame.payload, "tile payload");
  Xxh64 hash;
  hash.update(std::span(header).first(header_size));
  hash.update(frame.payload);
  frame.checksum = hash.digest();
  frame.size = header_size + g;
  if (sized) frame.attribute_section = read_attribute_section(position_ + frame.size, frame.size);
  return frame;
}

std::uint64_t FrameScanner::measured_payload_size(std::uint64_t at, std::uint64_t available) const {
  const std::string context = source_.name() + ": byte offset " + std::to_string(at) + ": " + tile_name(next_tile_);
  std::vector<std::uint8_t> head;
  std::uint64_t want = std::min<std::uint64_t>(kFirstHeadBytes, available);
  for (;;) {
    head.resize(static_cast<std::size_t>(want));
    read_exact_at(source_, at, head, "tile payload head");
    try {
      return measure_(head, context);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::Truncated) throw;
      if (want == available) fail(ErrorCode::Truncated, at, "payload head cut short by the end of the file");
    }
    want = std::min(2 * want, available);
  }
}

std::vector<std::uint8_t> FrameScanner::read_attribute_section(std::uint64_t at, std::uint64_t& frame_size) const {
  // The section's own head declares its length: a u16 count, then per
  // stream 7 bytes ending in its u32 size (io/attribute_blob.hpp). Every
  // length is compared with what is left of the file before it is read.
  const std::uint64_t file_size = source_.size();
  const std::uint64_t left = file_size - at;
  std::array<std::uint8_t, 2> count_bytes{};
  if (left < count_bytes.size()) fail(ErrorCode::Truncated, at, "attribute section cut short by the end of the file");
  read_exact_at(source_, at, count_bytes, "tile attribute section");
  const std::uint64_t table = 2 + kSectionEntryBytes * load_le<std::uint16_t>(count_bytes.data());
  if (left < table) fail(ErrorCode::Truncated, at, "attribute section cut short by the end of the file");
  std::vector<std::uint8_t> section(static_cast<std::size_t>(table));
  read_exact_at(source_, at, section, "tile attribute section");
  std::uint64_t length = table;
  for (std::size_t e = 2; e < section.size(); e += kSectionEntryBytes)
    length += load_le<std::uint32_t>(section.data() + e + 3);
  if (length > left || left - length < 8)
    fail(ErrorCode::Truncated, at,
         "attribute section of " + std::to_string(length) + " bytes and its checksum run past the end of the file (" +
             std::to_string(file_size) + " bytes)");
  section.resize(static_cast<std::size_t>(length + 8));
  read_exact_at(source_, at, section, "tile attribute section");
  const std::uint64_t stored = load_le<std::uint64_t>(section.data() + length);
  section.resize(static_cast<std::size_t>(length));
  if (xxh64(section) != stored)
    fail(ErrorCode::ChecksumMismatch, at + length, "attribute section checksum does not match its bytes");
  frame_size += length + 8;
  return section;
}

}  // namespace sspc::io
