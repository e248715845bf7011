#include "io/las_format.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kGuidBytes = 16;
constexpr std::size_t kIdentifierBytes = 32;
constexpr std::size_t kLegacyReturns = 5;
constexpr std::uint32_t kMaxLegacyCount = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kPointFormatOffset = 104;
constexpr std::size_t kScaleOffset = 131;

[[noreturn]] void fail(ErrorCode code, const std::string& name, std::size_t offset,
                       const std::string& what) {
  throw Error(code, name + ": byte offset " + std::to_string(offset) + ": " + what);
}

void check_point_layout(const LasHeader& h, std::uint8_t raw_format,
                        const std::string& name) {
  if (raw_format > kLasMaxPointFormat) {
    fail(ErrorCode::Corrupted, name, kPointFormatOffset,
         "point data format " + std::to_string(raw_format) + " is not one of 0..10");
  }
  if (h.record_length < kLasRecordLength[raw_format]) {
    fail(ErrorCode::Corrupted, name, kPointFormatOffset + 1,
         "point record length " + std::to_string(h.record_length) +
             " is shorter than the " + std::to_string(kLasRecordLength[raw_format]) +
             " bytes of point format " + std::to_string(raw_format));
  }
}

void check_frame_numbers(const LasFrame& f, const std::string& name) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(f.scale[a]) || f.scale[a] == 0 || !std::isfinite(f.offset[a])) {
      fail(ErrorCode::Corrupted, name, kScaleOffset,
           "scale and offset must be finite and the scale non-zero (axis " +
               std::to_string(a) + ": scale " + std::to_string(f.scale[a]) + ", offset " +
               std::to_string(f.offset[a]) + ")");
    }
  }
}

void check_offsets(const LasHeader& h, const std::string& name) {
  const std::uint16_t needed = las_header_size(h.frame.version_minor);
  if (h.header_size < needed) {
    fail(ErrorCode::Corrupted, name, 94,
         "header size " + std::to_string(h.header_size) + " is below the " +
             std::to_string(needed) + " bytes of LAS 1." +
             std::to_string(h.frame.version_minor));
  }
  if (h.point_data_offset < h.header_size) {
    fail(ErrorCode::Corrupted, name, 96,
         "offset to point data " + std::to_string(h.point_data_offset) +
             " is inside the header of " + std::to_string(h.header_size) + " bytes");
  }
}

}  // namespace

std::uint16_t las_header_size(std::uint8_t minor) {
  if (minor >= 4) return 375;
  if (minor == 3) return 235;
  return 227;
}

std::uint8_t las_min_minor(std::uint8_t point_format) {
  if (point_format >= 6) return 4;
  if (point_format >= 4) return 3;
  if (point_format >= 2) return 2;
  return 0;
}

LasHeader decode_las_header(std::span<const std::uint8_t> bytes,
                            const std::string& name) {
  ByteCursor in(bytes, name);
  const auto signature = in.take(4, "LAS signature");
  if (std::memcmp(signature.data(), "LASF", 4) != 0) {
    fail(ErrorCode::Corrupted, name, 0, "not a LAS file (no \"LASF\" signature)");
  }
  LasHeader h;
  LasFrame& f = h.frame;
  f.file_source_id = in.get<std::uint16_t>("file source id");
  f.global_encoding = in.get<std::uint16_t>("global encoding");
  in.take(kGuidBytes, "project GUID");
  const auto major = in.get<std::uint8_t>("version major");
  f.version_minor = in.get<std::uint8_t>("version minor");
  if (major != 1 || f.version_minor > 4) {
    fail(ErrorCode::VersionUnsupported, name, 24,
         "LAS version " + std::to_string(major) + "." + std::to_string(f.version_minor) +
             " (1.0 to 1.4 are read)");
  }
  f.system_identifier = in.fixed_string(kIdentifierBytes, "system identifier");
  f.generating_software = in.fixed_string(kIdentifierBytes, "generating software");
  in.take(4, "creation day and year");
  h.header_size = in.get<std::uint16_t>("header size");
  h.point_data_offset = in.get<std::uint32_t>("offset to point data");
  h.vlr_count = in.get<std::uint32_t>("number of VLRs");
  const auto raw_format = in.get<std::uint8_t>("point data format");
  h.record_length = in.get<std::uint16_t>("point record length");
  // LAZ sets the top bit (and LASzip 1.x the one below it as well).
  h.compressed = (raw_format & kLasCompressedBit) != 0;
  const std::uint8_t format = h.compressed ? static_cast<std::uint8_t>(raw_format & 0x3F) : raw_format;
  check_point_layout(h, format, name);
  f.point_format = format;
  h.point_count = in.get<std::uint32_t>("legacy point count");
  for (std::size_t r = 0; r < kLegacyReturns; ++r) {
    h.count_by_return[r] = in.get<std::uint32_t>("legacy points by return");
  }
  for (double& v : f.scale) v = in.get<double>("scale");
  for (double& v : f.offset) v = in.get<double>("offset");
  check_frame_numbers(f, name);
  for (int a = 0; a < 3; ++a) {
    h.max[a] = in.get<double>("bounding box");
    h.min[a] = in.get<double>("bounding box");
  }
  check_offsets(h, name);
  if (f.version_minor >= 3) in.take(8, "waveform data offset");
  if (f.version_minor >= 4) {
    h.first_evlr_offset = in.get<std::uint64_t>("offset to the first EVLR");
    h.evlr_count = in.get<std::uint32_t>("number of EVLRs");
    const auto count = in.get<std::uint64_t>("point count");
    // Writers of LAS 1.4 with small counts sometimes fill only the legacy field.
    if (count != 0) h.point_count = count;
    for (std::uint64_t& c : h.count_by_return) {
      c = in.get<std::uint64_t>("points by return");
    }
  }
  return h;
}

std::vector<std::uint8_t> encode_las_header(const LasHeader& h) {
  const LasFrame& f = h.frame;
  ByteAppender out;
  out.append({reinterpret_cast<const std::uint8_t*>("LASF"), 4});
  out.put<std::uint16_t>(f.file_source_id);
  out.put<std::uint16_t>(f.global_encoding);
  out.fixed_string("", kGuidBytes);
  out.put<std::uint8_t>(1);
  out.put<std::uint8_t>(f.version_minor);
  out.fixed_string(f.system_identifier, kIdentifierBytes);
  out.fixed_string(f.generating_software, kIdentifierBytes);
  out.put<std::uint32_t>(0);  // creation day and year: not known, left 0
  out.put<std::uint16_t>(h.header_size);
  out.put<std::uint32_t>(h.point_data_offset);
  out.put<std::uint32_t>(h.vlr_count);
  out.put<std::uint8_t>(static_cast<std::uint8_t>(f.point_format | (h.compressed ? kLasCompressedBit : 0)));
  out.put<std::uint16_t>(h.record_length);
  // LAS 1.4 keeps the legacy fields zero for formats 6..10 and for counts
  // they cannot hold.
  const bool legacy = f.point_format < 6 && h.point_count <= kMaxLegacyCount;
  out.put<std::uint32_t>(legacy ? static_cast<std::uint32_t>(h.point_count) : 0);
  for (std::size_t r = 0; r < kLegacyReturns; ++r) {
    out.put<std::uint32_t>(legacy ? static_cast<std::uint32_t>(h.count_by_return[r]) : 0);
  }
  for (double v : f.scale) out.put<double>(v);
  for (double v : f.offset) out.put<double>(v);
  for (int a = 0; a < 3; ++a) {
    out.put<double>(h.max[a]);
    out.put<double>(h.min[a]);
  }
  if (f.version_minor >= 3) out.put<std::uint64_t>(0);  // no waveform data
  if (f.version_minor >= 4) {
    out.put<std::uint64_t>(h.first_evlr_offset);
    out.put<std::uint32_t>(h.evlr_count);
    out.put<std::uint64_t>(h.point_count);
    for (std::uint64_t c : h.count_by_return) out.put<std::uint64_t>(c);
  }
  out.bytes().resize(h.header_size, 0);
  return std::move(out.bytes());
}

}  // namespace sspc::io
