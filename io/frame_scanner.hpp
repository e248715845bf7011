#pragma once
// Finds the tile frames of a container without its tile index, for a file
// whose footer or index is cut off or damaged (docs/format.md, "TileFrame",
// and docs/robustness.md, "Salvage of a cut file"). Frames follow the blobs
// with no gaps, in tile order, each starting with "STIL" and its tile
// number, so the extent of one frame gives where the next starts. A
// version 6 frame declares its payload size, and its attribute section its
// own streams, which the scanner checks against the section's XXH64; older
// frames declare no size at all, and only the codec can read the payload's
// head, which declares its streams: the caller's PayloadMeasure gives the
// payload's length. The scanner proves the framing, not the payload: the
// caller accepts a frame only when its payload decodes.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/byte_source.hpp"

namespace sspc::io {

enum class FrameLayout {
  Plain,           // before version 6: magic, tile number, payload
  WithAttributes,  // version 6: magic, tile number, u32 G, payload, section, XXH64
};

struct ScannedFrame {
  std::uint32_t tile = 0;
  std::uint64_t offset = 0;    // of the frame, in the file
  std::uint64_t size = 0;      // of the whole frame, as an index entry gives it
  std::uint64_t checksum = 0;  // as an index entry gives it (version 6: of the first 12 + G bytes)
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> attribute_section;  // version 6, less its XXH64 (checked)
};

// The length in bytes of the tile payload that `head` begins. `head` may
// hold the start of the payload only: the measure throws Truncated when it
// needs more of it (the scanner then gives it more, up to the end of the
// file), and any other sspc::Error when the bytes are not a payload head.
// `context` names the file, the tile and the byte offset for messages.
using PayloadMeasure =
    std::function<std::uint64_t(std::span<const std::uint8_t> head, const std::string& context)>;

class FrameScanner {
 public:
  // first_frame: where the blobs end. `source` must outlive the scanner.
  FrameScanner(const ByteSource& source, std::uint64_t first_frame, FrameLayout layout,
               PayloadMeasure measure);

  // The frame at position(), numbered next_tile(), when its framing is
  // whole (its bytes inside the file, its magic and number right, a version
  // 6 section matching its checksum); then position() moves past it.
  // Otherwise nullopt: stop_reason() says why, naming the file, the tile
  // and the byte offset, and next() gives nothing more until resync().
  // Throws only Io.
  std::optional<ScannedFrame> next();

  // Resumes the scan past damaged bytes: at the first offset >= `from`
  // where a frame magic is followed by a tile number >= `least_tile`
  // (frame numbers only grow), which becomes position() and next_tile().
  // Finds a candidate only: four bytes of a payload can read "STIL", so the
  // caller still accepts a frame only when its payload decodes. False when
  // the file holds no further candidate; the scan then stays stopped.
  // Throws only Io.
  bool resync(std::uint64_t from, std::uint32_t least_tile);

  std::uint64_t position() const { return position_; }
  std::uint32_t next_tile() const { return next_tile_; }
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  ScannedFrame read_frame() const;
  std::uint64_t measured_payload_size(std::uint64_t at, std::uint64_t available) const;
  // The section at `at` and its XXH64; adds their bytes to `frame_size`.
  std::vector<std::uint8_t> read_attribute_section(std::uint64_t at, std::uint64_t& frame_size) const;
  [[noreturn]] void fail(ErrorCode code, std::uint64_t offset, const std::string& what) const;

  const ByteSource& source_;
  FrameLayout layout_;
  PayloadMeasure measure_;
  std::uint64_t position_;
  std::uint32_t next_tile_ = 0;
  std::string stop_reason_;
};

}  // namespace sspc::io
