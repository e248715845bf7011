#include "io/container_writer.hpp"

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/checksum.hpp"

namespace sspc::io {

ContainerWriter::ContainerWriter(std::string path, const ContainerHeader& header,
                                 std::span<const std::uint8_t> parameters,
                                 std::span<const std::uint8_t> dictionary,
                                 std::span<const std::uint8_t> metadata,
                                 std::span<const std::uint8_t> attributes)
    : file_(std::move(path)), attributes_(!attributes.empty()) {
  const std::string problem = container_header_problem(header);
  if (!problem.empty()) {
    throw Error(ErrorCode::InvalidArgument, file_.target() + ": header " + problem);
  }
  if (parameters.size() > kMaxParametersSize || dictionary.size() > kMaxDictionarySize ||
      metadata.size() > kMaxMetadataSize || attributes.size() > kMaxAttributeBlobSize) {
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
                        static_cast<std::uint32_t>(metadata.size()),
                        static_cast<std::uint32_t>(attributes.size())};
  encode_file_header(header, sizes, 0, bytes);
  encode_file_header(header, sizes, file_header_checksum(bytes, parameters, dictionary, metadata, attributes),
                     bytes);
  file_.write(bytes);
  file_.write(parameters);
  file_.write(dictionary);
  file_.write(metadata);
  file_.write(attributes);
}

ContainerWriter::~ContainerWriter() = default;

std::uint32_t ContainerWriter::append_tile(std::span<const std::uint8_t> payload,
                                           const std::array<double, 3>& bbox_min,
                                           const std::array<double, 3>& bbox_max,
                                           std::uint64_t point_count,
                                           std::uint32_t seed_count,
                                           std::uint32_t direct_count,
                                           std::span<const std::uint8_t> attribute_section) {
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
  if (!attributes_ && !attribute_section.empty())
    throw Error(ErrorCode::InvalidArgument, where + "an attribute section in a file without attributes");
  if (payload.size() > 0xFFFFFFFFu) throw Error(ErrorCode::LimitExceeded, where + "payload over 4 GiB");
  const auto number = static_cast<std::uint32_t>(index_.size());
  std::array<std::uint8_t, kAttributeFrameHeaderSize> frame_bytes{};
  encode_tile_frame_header(number, std::span<std::uint8_t, kTileFrameHeaderSize>(frame_bytes.data(), kTileFrameHeaderSize));
  store_le<std::uint32_t>(frame_bytes.data() + kTileFrameHeaderSize, static_cast<std::uint32_t>(payload.size()));
  const std::span<const std::uint8_t> frame_header(frame_bytes.data(),
                                                   attributes_ ? kAttributeFrameHeaderSize : kTileFrameHeaderSize);
  Xxh64 hash;
  hash.update(frame_header);
  hash.update(payload);
  std::array<std::uint8_t, 8> section_hash{};
  if (attributes_) store_le<std::uint64_t>(section_hash.data(), xxh64(attribute_section));

  TileIndexEntry entry;
  entry.bbox_min = bbox_min;
  entry.bbox_max = bbox_max;
  entry.offset = file_.bytes_written();
  entry.size = frame_header.size() + payload.size() + (attributes_ ? attribute_section.size() + 8 : 0);
  entry.point_count = point_count;
  entry.seed_count = seed_count;
  entry.direct_count = direct_count;
  entry.checksum = hash.digest();
  file_.write(frame_header);
  file_.write(payload);
  if (attributes_) {
    file_.write(attribute_section);
    file_.write(section_hash);
  }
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
