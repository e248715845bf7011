#include "io/source_metadata.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"

namespace sspc::io {
namespace {

constexpr std::uint8_t kHasLasFrame = 1;
constexpr std::size_t kUserIdBytes = 16;
constexpr std::size_t kDescriptionBytes = 32;
constexpr std::size_t kIdentifierBytes = 32;
constexpr std::uint8_t kMaxLasMinor = 4;
constexpr std::uint8_t kMaxLasPointFormat = 10;
constexpr std::uint8_t kVersionWithoutSources = 1;
constexpr std::uint8_t kVersionWithSources = 2;
constexpr std::uint8_t kVersionWithNotKept = 3;
constexpr std::size_t kNotKeptBytes = 1024;
constexpr std::size_t kMaxNotKept = 256;
constexpr std::size_t kSourceNameBytes = 255;

void put_string(ByteAppender& out, const std::string& text, std::size_t limit,
                const char* what) {
  if (text.size() > limit) {
    throw Error(ErrorCode::LimitExceeded,
                std::string("source metadata: ") + what + " of " +
                    std::to_string(text.size()) + " bytes is over " +
                    std::to_string(limit));
  }
  out.put<std::uint8_t>(static_cast<std::uint8_t>(text.size()));
  const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
  out.append({p, text.size()});
}

void put_frame(ByteAppender& out, const LasFrame& las) {
  out.put<std::uint8_t>(las.version_minor);
  out.put<std::uint8_t>(las.point_format);
  out.put<std::uint16_t>(las.file_source_id);
  out.put<std::uint16_t>(las.global_encoding);
  for (double v : las.scale) out.put<double>(v);
  for (double v : las.offset) out.put<double>(v);
  put_string(out, las.system_identifier, kIdentifierBytes, "system identifier");
  put_string(out, las.generating_software, kIdentifierBytes, "generating software");
  if (las.kept_records.size() > 0xFFFF) {
    throw Error(ErrorCode::LimitExceeded, "source metadata: more than 65535 records");
  }
  out.put<std::uint16_t>(static_cast<std::uint16_t>(las.kept_records.size()));
  for (const LasRecord& r : las.kept_records) {
    put_string(out, r.user_id, kUserIdBytes, "record user id");
    out.put<std::uint16_t>(r.record_id);
    put_string(out, r.description, kDescriptionBytes, "record description");
    if (r.data.size() > kMaxSourceMetadataBytes) {
      throw Error(ErrorCode::LimitExceeded, "source metadata: record over the size limit");
    }
    out.put<std::uint32_t>(static_cast<std::uint32_t>(r.data.size()));
    out.append(r.data);
  }
}

void put_sources(ByteAppender& out, const std::vector<SourceFile>& sources) {
  if (sources.size() > 0xFFFFFFFFu) {
    throw Error(ErrorCode::LimitExceeded, "source metadata: more than 2^32 - 1 sources");
  }
  out.put<std::uint32_t>(static_cast<std::uint32_t>(sources.size()));
  for (const SourceFile& f : sources) {
    put_string(out, f.name, kSourceNameBytes, "source name");
    out.put<std::uint64_t>(f.points);
  }
}

void put_not_kept(ByteAppender& out, const std::vector<std::string>& not_kept) {
  if (not_kept.size() > kMaxNotKept)
    throw Error(ErrorCode::LimitExceeded, "source metadata: more than " + std::to_string(kMaxNotKept) +
                                              " descriptions of what was not kept");
  out.put<std::uint16_t>(static_cast<std::uint16_t>(not_kept.size()));
  for (const std::string& d : not_kept) {
    if (d.empty() || d.size() > kNotKeptBytes)
      throw Error(ErrorCode::LimitExceeded, "source metadata: a description of what was not kept of " +
                                                std::to_string(d.size()) + " bytes (1.." +
                                                std::to_string(kNotKeptBytes) + ")");
    out.put<std::uint16_t>(static_cast<std::uint16_t>(d.size()));
    out.append(std::span(reinterpret_cast<const std::uint8_t*>(d.data()), d.size()));
  }
}

// Reads the blob field by field; every failure names the byte offset.
class MetadataParser {
 public:
  MetadataParser(std::span<const std::uint8_t> bytes, const std::string& name)
      : in_(bytes, name) {}

  SourceMetadata run() {
    const auto version = in_.get<std::uint8_t>("metadata version");
    if (version < kVersionWithoutSources || version > kSourceMetadataVersion) {
      fail(ErrorCode::VersionUnsupported,
           "source metadata version " + std::to_string(version) + " (this build reads 1 to " +
               std::to_string(kSourceMetadataVersion) + ")", 0);
    }
    SourceMetadata metadata;
    const auto format = in_.get<std::uint8_t>("point format");
    if (format > static_cast<std::uint8_t>(PointFormat::Xyz)) {
      fail(ErrorCode::Corrupted, "unknown point format " + std::to_string(format), 1);
    }
    metadata.format = static_cast<PointFormat>(format);
    const auto flags = in_.get<std::uint8_t>("flags");
    if ((flags & ~kHasLasFrame) != 0) {
      fail(ErrorCode::Corrupted, "reserved flag bits set", 2);
    }
    if (flags & kHasLasFrame) metadata.las = frame();
    if (version >= kVersionWithSources) metadata.sources = sources(version);
    if (version >= kVersionWithNotKept) metadata.not_kept = not_kept();
    if (in_.remaining() != 0) {
      fail(ErrorCode::Corrupted,
           std::to_string(in_.remaining()) + " bytes after the metadata", in_.position());
    }
    return metadata;
  }

 private:
  [[noreturn]] void fail(ErrorCode code, const std::string& what, std::size_t at) {
    in_.seek(at);
    throw Error(code, in_.where() + what);
  }

  std::string string(std::size_t limit, const char* what) {
    const std::size_t at = in_.position();
    const auto length = in_.get<std::uint8_t>(what);
    if (length > limit) {
      fail(ErrorCode::Corrupted,
           std::string(what) + " of " + std::to_string(length) + " bytes is over " +
               std::to_string(limit), at);
    }
    const auto raw = in_.take(length, what);
    return std::string(raw.begin(), raw.end());
  }

  LasFrame frame() {
    LasFrame las;
    const std::size_t at = in_.position();
    las.version_minor = in_.get<std::uint8_t>("LAS minor version");
    las.point_format = in_.get<std::uint8_t>("LAS point format");
    if (las.version_minor > kMaxLasMinor || las.point_format > kMaxLasPointFormat) {
      fail(ErrorCode::Corrupted,
           "LAS 1." + std::to_string(las.version_minor) + " point format " +
               std::to_string(las.point_format) + " does not exist", at);
    }
    las.file_source_id = in_.get<std::uint16_t>("file source id");
    las.global_encoding = in_.get<std::uint16_t>("global encoding");
    const std::size_t numbers = in_.position();
    for (double& v : las.scale) v = in_.get<double>("scale");
    for (double& v : las.offset) v = in_.get<double>("offset");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(las.scale[a]) || las.scale[a] == 0 || !std::isfinite(las.offset[a])) {
        fail(ErrorCode::Corrupted, "scale and offset must be finite, scale non-zero", numbers);
      }
    }
    las.system_identifier = string(kIdentifierBytes, "system identifier");
    las.generating_software = string(kIdentifierBytes, "generating software");
    const auto count = in_.get<std::uint16_t>("record count");
    for (std::uint16_t i = 0; i < count; ++i) las.kept_records.push_back(record());
    return las;
  }

  // Version 2's list; an empty one is written as version 1, so it is refused
  // there to keep one serialized form per metadata (version 3 may list none).
  std::vector<SourceFile> sources(std::uint8_t version) {
    const std::size_t at = in_.position();
    const auto count = in_.get<std::uint32_t>("source count");
    if (count == 0 && version == kVersionWithSources)
      fail(ErrorCode::Corrupted, "version 2 source metadata lists no source", at);
    std::vector<SourceFile> list;
    // Grown as entries parse: a count the bytes cannot hold fails at the
    // first missing entry, before much is allocated.
    for (std::uint32_t i = 0; i < count; ++i) {
      SourceFile f;
      f.name = string(kSourceNameBytes, "source name");
      f.points = in_.get<std::uint64_t>("source point count");
      list.push_back(std::move(f));
    }
    return list;
  }

  // Version 3's list: at least one entry (none is written as version 1 or 2).
  std::vector<std::string> not_kept() {
    const std::size_t at = in_.position();
    const auto count = in_.get<std::uint16_t>("not-kept count");
    if (count == 0 || count > kMaxNotKept)
      fail(ErrorCode::Corrupted, "a not-kept count of " + std::to_string(count) + " (1.." +
                                     std::to_string(kMaxNotKept) + ")", at);
    std::vector<std::string> list;
    for (std::uint16_t i = 0; i < count; ++i) {
      const std::size_t entry = in_.position();
      const auto length = in_.get<std::uint16_t>("not-kept length");
      if (length == 0 || length > kNotKeptBytes)
        fail(ErrorCode::Corrupted, "a not-kept description of " + std::to_string(length) + " bytes (1.." +
                                       std::to_string(kNotKeptBytes) + ")", entry);
      const auto raw = in_.take(length, "not-kept description");
      list.emplace_back(raw.begin(), raw.end());
    }
    return list;
  }

  LasRecord record() {
    LasRecord r;
    r.user_id = string(kUserIdBytes, "record user id");
    r.record_id = in_.get<std::uint16_t>("record id");
    r.description = string(kDescriptionBytes, "record description");
    // take() checks the length against the bytes present before any copy.
    const auto length = in_.get<std::uint32_t>("record length");
    const auto raw = in_.take(length, "record data");
    r.data.assign(raw.begin(), raw.end());
    return r;
  }

  ByteCursor in_;
};

}  // namespace

bool is_crs_record(const std::string& user_id, std::uint16_t record_id) {
  return user_id == "LASF_Projection" &&
         (record_id == 34735 || record_id == 34736 || record_id == 34737 ||
          record_id == 2112);
}

namespace {

// The GeoTIFF keys held in place (location 0) of a GeoKeyDirectory record.
std::vector<std::pair<std::uint16_t, std::uint16_t>> geo_keys(const std::vector<std::uint8_t>& data) {
  const auto u16 = [&](std::size_t i) {
    return static_cast<std::uint16_t>(data[2 * i] | (data[2 * i + 1] << 8));
  };
  std::vector<std::pair<std::uint16_t, std::uint16_t>> keys;
  if (data.size() < 8) return keys;
  const std::size_t count = u16(3);
  for (std::size_t k = 0; k < count && 2 * (4 + 4 * k + 4) <= data.size(); ++k)
    if (u16(4 + 4 * k + 1) == 0) keys.emplace_back(u16(4 + 4 * k), u16(4 + 4 * k + 3));
  return keys;
}

}  // namespace

std::string crs_description(const LasFrame& frame) {
  for (const LasRecord& r : frame.kept_records)
    if (r.user_id == "LASF_Projection" && r.record_id == 2112) {
      std::string wkt(r.data.begin(), r.data.end());
      wkt = wkt.substr(0, wkt.find('\0'));
      return wkt.empty() ? "an empty WKT record" : wkt;
    }
  for (const LasRecord& r : frame.kept_records) {
    if (!(r.user_id == "LASF_Projection" && r.record_id == 34735)) continue;
    std::uint16_t projected = 0, geographic = 0, vertical = 0;
    for (const auto& [key, value] : geo_keys(r.data)) {
      if (key == 3072) projected = value;
      if (key == 2048) geographic = value;
      if (key == 4096) vertical = value;
    }
    const std::uint16_t horizontal = projected != 0 ? projected : geographic;
    // 32767 is GeoTIFF's "user-defined": no code to name.
    if (horizontal == 0 || horizontal == 32767) return "GeoTIFF keys without an EPSG code";
    std::string out = "EPSG:" + std::to_string(horizontal);
    if (vertical != 0 && vertical != 32767) out += "+" + std::to_string(vertical);
    return out;
  }
  return {};
}

bool is_extra_bytes_record(const std::string& user_id, std::uint16_t record_id) {
  return user_id == "LASF_Spec" && record_id == 4;
}

bool is_kept_record(const std::string& user_id, std::uint16_t record_id) {
  return is_crs_record(user_id, record_id) || is_extra_bytes_record(user_id, record_id);
}

std::vector<std::uint8_t> serialize_source_metadata(const SourceMetadata& metadata) {
  ByteAppender out;
  const std::uint8_t version = !metadata.not_kept.empty() ? kVersionWithNotKept
                               : !metadata.sources.empty() ? kVersionWithSources
                                                           : kVersionWithoutSources;
  out.put<std::uint8_t>(version);
  out.put<std::uint8_t>(static_cast<std::uint8_t>(metadata.format));
  out.put<std::uint8_t>(metadata.las ? kHasLasFrame : 0);
  if (metadata.las) put_frame(out, *metadata.las);
  if (version >= kVersionWithSources) put_sources(out, metadata.sources);
  if (version >= kVersionWithNotKept) put_not_kept(out, metadata.not_kept);
  if (out.bytes().size() > kMaxSourceMetadataBytes) {
    throw Error(ErrorCode::LimitExceeded,
                "source metadata: " + std::to_string(out.bytes().size()) +
                    " bytes is over the limit of " +
                    std::to_string(kMaxSourceMetadataBytes));
  }
  return std::move(out.bytes());
}

SourceMetadata parse_source_metadata(std::span<const std::uint8_t> bytes,
                                     const std::string& name) {
  if (bytes.size() > kMaxSourceMetadataBytes) {
    throw Error(ErrorCode::LimitExceeded,
                name + ": byte offset 0: source metadata of " + std::to_string(bytes.size()) +
                    " bytes is over the limit of " + std::to_string(kMaxSourceMetadataBytes));
  }
  return MetadataParser(bytes, name).run();
}

}  // namespace sspc::io
