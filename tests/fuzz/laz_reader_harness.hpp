#pragma once
// Arbitrary bytes as a LAZ chunk of point formats 0-5 (items version 1 or
// 2, extra bytes or not), as a chunk table, or as a whole point data
// section (table offset, chunks, table) behind LazRecordReader: the
// decoders either decode or throw sspc::Error, and never read or write
// outside their buffers. Byte 0 picks the entry point, bytes 1-3 the
// layout; the rest is the chunk, table or point data.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/laz/laz_chunk_table.hpp"
#include "io/laz/laz_pointwise_chunk.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_vlr.hpp"

namespace sspc::io::laz::fuzz {

// The fuzz input as a file, without linking the io library.
class InputSource final : public sspc::io::ByteSource {
 public:
  explicit InputSource(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  const std::string& name() const override { return name_; }
  std::uint64_t size() const override { return bytes_.size(); }
  std::size_t read_at(std::uint64_t offset, std::span<std::uint8_t> out) const override {
    if (offset >= bytes_.size()) return 0;
    const std::size_t n = std::min<std::size_t>(out.size(), bytes_.size() - offset);
    std::memcpy(out.data(), bytes_.data() + offset, n);
    return n;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::string name_ = "fuzz";
};

// Feeds one input; only sspc::Error may escape the decoders, and is
// swallowed here.
inline void feed_laz_reader(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return;
  const std::span<const std::uint8_t> body(data + 4, size - 4);
  try {
    if ((data[0] & 3) == 3) {
      // Point data of up to 255 points of format 1 in chunks of 1..16.
      LazVlr vlr = default_laz_vlr(1, 28, 1u + (data[1] & 15u));
      LazRecordReader reader(std::make_shared<InputSource>(body), 0, data[2], 28, 1, vlr);
      std::vector<std::uint8_t> out(64 * 28);
      while (reader.read(out, 64) != 0) {
      }
      return;
    }
    if (data[0] & 1) {
      // A chunk table for up to 255 points in chunks of 1..16, or variable.
      const std::uint32_t chunk_size = (data[1] & 0x80) ? kVariableChunkSize : 1u + (data[1] & 15u);
      decode_laz_chunk_table(body, 8, 8 + 4096, data[2], chunk_size, "fuzz");
      return;
    }
    const std::uint8_t format = data[1] % 6;
    const std::uint16_t extra = data[2] & 7;
    const std::uint16_t lengths[] = {20, 28, 26, 34, 57, 63};
    LazVlr vlr = default_laz_vlr(format, static_cast<std::uint16_t>(lengths[format] + extra));
    if (data[2] & 8) {
      for (auto& item : vlr.items) item.version = 1;
    }
    const std::size_t points = data[3];
    std::vector<std::uint8_t> records(points * laz_record_length(vlr.items));
    decode_pointwise_chunk(vlr.items, body, points, records, {"fuzz", 0, 4}, (data[0] & 2) == 0);
  } catch (const sspc::Error&) {
  }
}

}  // namespace sspc::io::laz::fuzz
