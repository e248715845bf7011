#include "io/container_writer.hpp"

#include "error/error.hpp"
#include "io/checksum.hpp"

namespace sspc::io {

ContainerWriter::ContainerWriter(std::string path, const ContainerHeader& header,
                                 std::span<const std::uint8_t> parameters,
                                 std::span<const std::uint8_t> dictionary,
                                 std::span<const std::uint8_t> metadata)
    : file_(std::move(path)) {
  const std::string problem = container_header_problem(header);
  if (!problem.empty()) {
    throw Error(ErrorCode::InvalidArgument, file_.target() + ": header " + problem);
  }
  if (parameters.size() > kMaxParametersSize || dictionary.size() > kMaxDictionarySize ||
      metadata.size() > kMaxMetadataSize) {
    throw Error(ErrorCode::LimitExceeded,
                file_.target() + ": parameters (" + std::to_string(parameters.size()) +
                    " bytes), dictionary (" + std::to_string(dictionary.size()) +
                    " bytes) or metadata (" + std::to_string(metadata.size()) +
                    " bytes) over the limit of " + std::to_string(kMaxParametersSize) + " / " +
                    std::to_string(kMaxDictionarySize) + " / " + std::to_string(kMaxMetadataSize));
  }
  std::array<std::uint8_t, kFileHeaderSize> bytes{};
  const BlobSizes sizes{static_cast<std::uint32_t>(parameters.size()),
                        static_cast<std::uint32_t>(dictionary.size()),
                        static_cast<std::uint32_t>(metadata.size())};
  encode_file_header(header, sizes, 0, bytes);
  encode_file_header(header, sizes, file_header_checksum(bytes, parameters, dictionary, metadata), bytes);
  file_.write(bytes);
  file_.write(parameters);
  file_.write(dictionary);
  file_.write(metadata);
}

ContainerWriter::~ContainerWriter() = default;

std::uint32_t ContainerWriter::append_tile(std::span<const std::uint8_t> payload,
                                           const std::array<double, 3>& bbox_min,
                                           const std::array<double, 3>& bbox_max,
                                           std::uint64_t point_count,
                                           std::uint32_t seed_count,
                                           std::uint32_t direct_count) {
  const std::string where =
      file_.target() + ": tile " + std::to_string(index_.size()) + ": ";
  const std::string problem = bbox_problem(bbox_min, bbox_max);
  if (!problem.empty()) throw Error(ErrorCode::InvalidArgument, where + problem);
  if (point_count > kMaxTilePointCount) {
    throw Error(ErrorCode::LimitExceeded,
                where + std::to_string(point_count) + " points, over the limit " +
                    std::to_string(kMaxTilePointCount));
  }
  if (index_.size() >= kMaxTileCount) {
    throw Error(ErrorCode::LimitExceeded,
                where + "over the limit of " + std::to_string(kMaxTileCount) +
                    " tiles");
  }
  const auto number = static_cast<std::uint32_t>(index_.size());
  std::array<std::uint8_t, kTileFrameHeaderSize> frame_header{};
  encode_tile_frame_header(number, frame_header);
  Xxh64 hash;
  hash.update(frame_header);
  hash.update(payload);

  TileIndexEntry entry;
  entry.bbox_min = bbox_min;
  entry.bbox_max = bbox_max;
  entry.offset = file_.bytes_written();
  entry.size = kTileFrameHeaderSize + payload.size();
  entry.point_count = point_count;
  entry.seed_count = seed_count;
  entry.direct_count = direct_count;
  entry.checksum = hash.digest();
  file_.write(frame_header);
  file_.write(payload);
  index_.push_back(entry);
  return number;
}

void ContainerWriter::commit() {
  if (file_.committed()) return;
  std::vector<std::uint8_t> index(index_.size() * kTileIndexEntrySize);
  for (std::size_t i = 0; i < index_.size(); ++i) {
    encode_tile_index_entry(
        index_[i], std::span<std::uint8_t, kTileIndexEntrySize>(
                       index.data() + i * kTileIndexEntrySize, kTileIndexEntrySize));
  }
  const std::uint64_t index_offset = file_.bytes_written();
  std::array<std::uint8_t, kFooterSize> footer{};
  encode_footer(index_offset, index_.size(), xxh64(index), footer);
  file_.write(index);
  file_.write(footer);
  file_.commit();
}

}  // namespace sspc::io
