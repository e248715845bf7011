#include "io/point_reader.hpp"

#include "error/error.hpp"
#include "io/source_metadata.hpp"

namespace sspc::io {

const SourceMetadata& PointReader::metadata() const {
  static const SourceMetadata kFormatOnly{};
  return kFormatOnly;
}

const std::vector<AttributeField>& PointReader::attribute_fields() const {
  static const std::vector<AttributeField> kNone;
  return kNone;
}

void PointReader::start_at(std::uint64_t record) {
  if (record == 0) return;
  throw Error(ErrorCode::InvalidArgument,
              path() + ": a read cannot start at point " + std::to_string(record) + " of this file");
}

void PointReader::read_text_bytes(std::uint64_t first, std::uint64_t last) {
  throw Error(ErrorCode::InvalidArgument, path() + ": bytes " + std::to_string(first) + ".." + std::to_string(last) +
                                              ": this file is not read by byte ranges");
}

PointBlock read_all(PointReader& reader) {
  // Readers check declared counts against the file size, so reserving for
  // the declared count cannot be tricked into a huge allocation.
  constexpr std::size_t kBlock = std::size_t{1} << 18;
  PointBlock all;
  all.set_attribute_fields(reader.attribute_fields());
  all.xyz.reserve(3 * reader.point_count());
  if (reader.has_normals()) all.normals.reserve(3 * reader.point_count());
  PointBlock block;
  while (reader.read(block, kBlock) > 0) {
    all.append_all(block);
  }
  return all;
}

}  // namespace sspc::io
