#include "io/point_reader.hpp"

#include "io/source_metadata.hpp"

namespace sspc::io {

const SourceMetadata& PointReader::metadata() const {
  static const SourceMetadata kFormatOnly{};
  return kFormatOnly;
}

PointBlock read_all(PointReader& reader) {
  // Readers check declared counts against the file size, so reserving for
  // the declared count cannot be tricked into a huge allocation.
  constexpr std::size_t kBlock = std::size_t{1} << 18;
  PointBlock all;
  all.xyz.reserve(3 * reader.point_count());
  if (reader.has_normals()) all.normals.reserve(3 * reader.point_count());
  PointBlock block;
  while (reader.read(block, kBlock) > 0) {
    all.xyz.insert(all.xyz.end(), block.xyz.begin(), block.xyz.end());
    all.normals.insert(all.normals.end(), block.normals.begin(),
                       block.normals.end());
  }
  return all;
}

}  // namespace sspc::io
