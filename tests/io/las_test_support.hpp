#pragma once
// LAS files assembled byte by byte at the offsets of the ASPRS tables,
// independently of io/las_format, so that the reader is checked against
// the specification rather than against our own writer.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/byte_order.hpp"

namespace sspc::io::test {

struct LasSpec {
  std::uint8_t minor = 2;
  std::uint8_t point_format = 0;  // the raw byte, compression bits included
  std::uint16_t record_length = 20;
  std::uint16_t header_size = 227;
  std::uint32_t vlr_count = 0;
  std::uint32_t legacy_count = 0;
  std::uint64_t count = 0;  // the 1.4 field
  double scale[3] = {0.01, 0.01, 0.01};
  double offset[3] = {0, 0, 0};
  std::uint64_t first_evlr = 0;
  std::uint32_t evlr_count = 0;
  std::uint32_t point_data_offset = 0;  // 0: right after header and records
};

inline void put_at(std::vector<std::uint8_t>& b, std::size_t at, const void* p, std::size_t n) {
  if (b.size() < at + n) b.resize(at + n);
  std::memcpy(b.data() + at, p, n);
}
template <class T>
void put_le_at(std::vector<std::uint8_t>& b, std::size_t at, T value) {
  std::uint8_t raw[sizeof(T)];
  store_le<T>(raw, value);
  put_at(b, at, raw, sizeof(T));
}

// A VLR (or EVLR when `extended`) with its header.
inline std::vector<std::uint8_t> las_record(const std::string& user, std::uint16_t id,
                                            const std::vector<std::uint8_t>& data,
                                            bool extended = false) {
  std::vector<std::uint8_t> r(extended ? 60 : 54, 0);
  std::memcpy(r.data() + 2, user.data(), user.size());
  put_le_at<std::uint16_t>(r, 18, id);
  if (extended) {
    put_le_at<std::uint64_t>(r, 20, data.size());
    std::memcpy(r.data() + 28, "desc", 4);
  } else {
    put_le_at<std::uint16_t>(r, 20, static_cast<std::uint16_t>(data.size()));
    std::memcpy(r.data() + 22, "desc", 4);
  }
  r.insert(r.end(), data.begin(), data.end());
  return r;
}

// Header, then `records` (the VLRs), then `points` (raw records).
inline std::vector<std::uint8_t> las_file(const LasSpec& s, const std::vector<std::uint8_t>& records,
                                          const std::vector<std::uint8_t>& points) {
  std::vector<std::uint8_t> b(s.header_size, 0);
  std::memcpy(b.data(), "LASF", 4);
  b[24] = 1;
  b[25] = s.minor;
  std::memcpy(b.data() + 26, "test system", 11);
  std::memcpy(b.data() + 58, "test software", 13);
  put_le_at<std::uint16_t>(b, 94, s.header_size);
  const std::uint32_t data_offset =
      s.point_data_offset ? s.point_data_offset
                          : static_cast<std::uint32_t>(s.header_size + records.size());
  put_le_at<std::uint32_t>(b, 96, data_offset);
  put_le_at<std::uint32_t>(b, 100, s.vlr_count);
  b[104] = s.point_format;
  put_le_at<std::uint16_t>(b, 105, s.record_length);
  put_le_at<std::uint32_t>(b, 107, s.legacy_count);
  for (int a = 0; a < 3; ++a) {
    put_le_at<double>(b, 131 + 8 * a, s.scale[a]);
    put_le_at<double>(b, 155 + 8 * a, s.offset[a]);
  }
  if (s.minor >= 4 && s.header_size >= 375) {
    put_le_at<std::uint64_t>(b, 235, s.first_evlr);
    put_le_at<std::uint32_t>(b, 243, s.evlr_count);
    put_le_at<std::uint64_t>(b, 247, s.count);
  }
  b.insert(b.end(), records.begin(), records.end());
  b.resize(data_offset, 0);
  b.insert(b.end(), points.begin(), points.end());
  return b;
}

// One point record of `length` bytes with X, Y, Z and filler elsewhere.
inline void append_las_point(std::vector<std::uint8_t>& points, std::uint16_t length,
                             std::int32_t x, std::int32_t y, std::int32_t z) {
  const std::size_t at = points.size();
  points.resize(at + length, 0xAB);
  put_le_at<std::int32_t>(points, at, x);
  put_le_at<std::int32_t>(points, at + 4, y);
  put_le_at<std::int32_t>(points, at + 8, z);
}

}  // namespace sspc::io::test
