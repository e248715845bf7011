#pragma once
// Just enough of LAS 1.4 / LAZ / COPC to find the point records of an
// uncompressed file and the layered chunks of a compressed one, written
// apart from the reader under test: the header fields, the "laszip
// encoded" VLR's item list, and the chunk table (its entries are coded
// with the LAZ integer coder).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/byte_order.hpp"
#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_items.hpp"

namespace sspc::test {

inline std::optional<std::vector<std::uint8_t>> read_shared_las(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(SSPC_SHARED_DATA) / "las" / name;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

struct LasFileView {
  std::vector<std::uint8_t> bytes;
  std::uint8_t point_format = 0;  // compressed bit cleared
  bool compressed = false;
  std::uint16_t record_length = 0;
  std::uint32_t point_data_offset = 0;
  std::uint64_t point_count = 0;
  double scale[3]{}, offset[3]{};
  std::vector<io::laz::LazItem> items;  // LAZ only

  template <class T>
  T at(std::size_t pos) const {
    return io::load_le<T>(bytes.data() + pos);
  }
  // The uncompressed point records (LAS only).
  std::span<const std::uint8_t> records() const {
    return std::span<const std::uint8_t>(bytes).subspan(point_data_offset,
                                                        point_count * record_length);
  }
};

inline LasFileView parse_las(std::vector<std::uint8_t> bytes) {
  LasFileView f;
  f.bytes = std::move(bytes);
  const std::uint8_t minor = f.bytes[25];
  const auto header_size = f.at<std::uint16_t>(94);
  f.point_data_offset = f.at<std::uint32_t>(96);
  const auto vlr_count = f.at<std::uint32_t>(100);
  f.point_format = f.bytes[104] & 0x3F;
  f.compressed = (f.bytes[104] & 0x80) != 0;
  f.record_length = f.at<std::uint16_t>(105);
  f.point_count = minor >= 4 ? f.at<std::uint64_t>(247) : f.at<std::uint32_t>(107);
  for (int i = 0; i < 3; ++i) {
    f.scale[i] = f.at<double>(131 + 8 * i);
    f.offset[i] = f.at<double>(155 + 8 * i);
  }
  std::size_t p = header_size;
  for (std::uint32_t v = 0; v < vlr_count; ++v) {
    const std::string user(reinterpret_cast<const char*>(f.bytes.data() + p + 2));
    const auto record = f.at<std::uint16_t>(p + 18);
    const auto length = f.at<std::uint16_t>(p + 20);
    if (user == "laszip encoded" && record == 22204) {
      const std::size_t q = p + 54;
      const auto n = f.at<std::uint16_t>(q + 32);
      for (std::uint16_t k = 0; k < n; ++k) {
        io::laz::LazItem item;
        item.type = static_cast<io::laz::ItemType>(f.at<std::uint16_t>(q + 34 + 6 * k));
        item.size = f.at<std::uint16_t>(q + 36 + 6 * k);
        item.version = f.at<std::uint16_t>(q + 38 + 6 * k);
        f.items.push_back(item);
      }
    }
    p += 54 + length;
  }
  return f;
}

struct ChunkEntry {
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::uint64_t points = 0;
};

// The chunks of a LAZ file whose chunk size is variable (COPC) or fixed.
inline std::vector<ChunkEntry> read_chunk_table(const LasFileView& f, std::uint32_t chunk_size) {
  const auto table = static_cast<std::size_t>(f.at<std::int64_t>(f.point_data_offset));
  const auto count = f.at<std::uint32_t>(table + 4);
  io::laz::ArithmeticDecoder in(std::span<const std::uint8_t>(f.bytes).subspan(table + 8));
  io::laz::IntegerCoder ic(32, 2);
  std::vector<ChunkEntry> chunks(count);
  std::uint64_t start = f.point_data_offset + 8;
  std::int32_t last_points = 0, last_bytes = 0;
  std::uint64_t points_left = f.point_count;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (chunk_size == io::laz::kVariableChunkSize) {
      last_points = ic.decode(in, last_points, 0);
      chunks[i].points = static_cast<std::uint32_t>(last_points);
    } else {
      chunks[i].points = std::min<std::uint64_t>(chunk_size, points_left);
    }
    points_left -= chunks[i].points;
    last_bytes = ic.decode(in, last_bytes, 1);
    chunks[i].bytes = static_cast<std::uint32_t>(last_bytes);
    chunks[i].offset = start;
    start += chunks[i].bytes;
  }
  return chunks;
}

// The items of LAS point format 6 to 10 with `extra` bytes after it.
inline std::vector<io::laz::LazItem> layered_items(std::uint8_t format, std::uint16_t extra,
                                                   std::uint16_t version = 3) {
  using io::laz::ItemType;
  std::vector<io::laz::LazItem> items{{ItemType::Point14, 30, version}};
  if (format == 7) items.push_back({ItemType::Rgb14, 6, version});
  if (format == 8 || format == 10) items.push_back({ItemType::RgbNir14, 8, version});
  if (format == 9 || format == 10) items.push_back({ItemType::WavePacket14, 29, version});
  if (extra != 0) items.push_back({ItemType::Byte14, extra, version});
  return items;
}

}  // namespace sspc::test
