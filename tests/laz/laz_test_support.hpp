#pragma once
// Small LAS/LAZ file access for the LAZ tests: the header fields the
// record codec needs and the LASzip VLR payload, parsed from the bytes so
// the tests do not depend on the LAS reader.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/byte_order.hpp"

namespace sspc::io::laz::test {

struct LasFileInfo {
  std::vector<std::uint8_t> bytes;
  std::uint32_t point_data_offset = 0;
  std::uint8_t point_format = 0;
  bool compressed = false;
  std::uint16_t record_length = 0;
  std::uint64_t point_count = 0;
  std::vector<std::uint8_t> laszip_vlr;  // payload, empty when absent
};

inline std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline LasFileInfo parse_las(const std::string& path) {
  LasFileInfo f;
  f.bytes = read_file_bytes(path);
  const std::uint8_t* p = f.bytes.data();
  const std::uint16_t header_size = load_le<std::uint16_t>(p + 94);
  f.point_data_offset = load_le<std::uint32_t>(p + 96);
  const std::uint32_t vlr_count = load_le<std::uint32_t>(p + 100);
  f.point_format = p[104] & 0x3F;
  f.compressed = (p[104] & 0x80) != 0;
  f.record_length = load_le<std::uint16_t>(p + 105);
  f.point_count = load_le<std::uint32_t>(p + 107);
  if (p[25] >= 4 && header_size >= 375 && f.point_count == 0) f.point_count = load_le<std::uint64_t>(p + 247);
  std::size_t at = header_size;
  for (std::uint32_t i = 0; i < vlr_count && at + 54 <= f.bytes.size(); ++i) {
    const std::string user(reinterpret_cast<const char*>(p + at + 2), strnlen(reinterpret_cast<const char*>(p + at + 2), 16));
    const std::uint16_t id = load_le<std::uint16_t>(p + at + 18);
    const std::uint16_t length = load_le<std::uint16_t>(p + at + 20);
    if (user == "laszip encoded" && id == 22204) {
      f.laszip_vlr.assign(p + at + 54, p + at + 54 + length);
    }
    at += 54 + length;
  }
  return f;
}

inline std::string shared_las(const std::string& file) {
  return std::string(SSPC_SHARED_DATA) + "/las/" + file;
}

inline bool have_shared(const std::string& file) { return std::filesystem::exists(shared_las(file)); }

}  // namespace sspc::io::laz::test
