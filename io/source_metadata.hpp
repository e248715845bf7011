#pragma once
// What a reader learned about the frame of its input that a writer needs to
// give the same frame back: for LAS, the version, point format, scale,
// offset, identification strings and the coordinate system records; and
// the input files with their point counts (several make one scene). It
// travels inside a container as a compact blob (layout in
// docs/formats-io.md): little-endian, versioned, every length checked on
// parse, at most kMaxSourceMetadataBytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/point_format.hpp"

namespace sspc::io {

// A LAS variable length record (or extended one), kept verbatim.
struct LasRecord {
  std::string user_id;      // at most 16 bytes
  std::uint16_t record_id = 0;
  std::string description;  // at most 32 bytes
  std::vector<std::uint8_t> data;

  bool operator==(const LasRecord&) const = default;
};

// The records that carry a LAS file's coordinate system: user id
// "LASF_Projection", record ids 34735 (GeoKeyDirectory), 34736
// (GeoDoubleParams), 34737 (GeoAsciiParams) and 2112 (OGC WKT).
bool is_crs_record(const std::string& user_id, std::uint16_t record_id);
// The record that describes a LAS 1.4 point's extra bytes: user id
// "LASF_Spec", record id 4.
bool is_extra_bytes_record(const std::string& user_id, std::uint16_t record_id);
// What a LAS reader keeps verbatim: the coordinate system records and the
// extra-bytes description.
bool is_kept_record(const std::string& user_id, std::uint16_t record_id);

struct LasFrame {
  std::uint8_t version_minor = 2;  // LAS 1.<minor>, 0..4
  std::uint8_t point_format = 0;   // 0..10, without compression bits
  std::uint16_t file_source_id = 0;
  std::uint16_t global_encoding = 0;
  std::array<double, 3> scale{0.001, 0.001, 0.001};
  std::array<double, 3> offset{0, 0, 0};
  std::string system_identifier;    // at most 32 bytes
  std::string generating_software;  // at most 32 bytes
  // The coordinate system records and the extra-bytes description, in file
  // order, VLRs then EVLRs.
  std::vector<LasRecord> kept_records;

  bool operator==(const LasFrame&) const = default;
};

// One file of the input: its name without directory, and its points.
struct SourceFile {
  std::string name;  // at most 255 bytes
  std::uint64_t points = 0;

  bool operator==(const SourceFile&) const = default;
};

struct SourceMetadata {
  PointFormat format = PointFormat::Ply;
  std::optional<LasFrame> las;  // LAS inputs only
  // The files the points came from, in the order they were read; empty when
  // not known (a version 1 blob).
  std::vector<SourceFile> sources;
  // What the input held that its reader could not keep (wave packet
  // descriptors, a PLY's list properties, ...), as the reader described
  // it, so that a container says so long after its compression; empty when
  // nothing was left out, or not known (blobs before version 3).
  std::vector<std::string> not_kept;

  bool operator==(const SourceMetadata&) const = default;
};

// Version 2 adds the source list, version 3 the list of what was not kept.
// A blob is written in the lowest version that holds it (without sources
// or anything left out, version 1), so every blob has one serialized form.
inline constexpr std::uint8_t kSourceMetadataVersion = 3;
inline constexpr std::size_t kMaxSourceMetadataBytes = std::size_t{1} << 20;

// Throws LimitExceeded when a string or the whole blob is over its limit.
std::vector<std::uint8_t> serialize_source_metadata(const SourceMetadata& metadata);

// Throws Truncated, Corrupted, VersionUnsupported or LimitExceeded naming
// `name` and the byte offset; never reads outside `bytes`.
SourceMetadata parse_source_metadata(std::span<const std::uint8_t> bytes,
                                     const std::string& name);

// What a LAS frame says of its coordinate system, for reports: the OGC WKT
// record's text when there is one, else "EPSG:<code>" from the GeoTIFF keys
// (projected, else geographic; "+<code>" for a vertical one), else empty.
// Records that do not parse are described as such, never thrown on.
std::string crs_description(const LasFrame& frame);

}  // namespace sspc::io
