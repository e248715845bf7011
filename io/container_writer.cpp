#include "io/container_writer.hpp"

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/checksum.hpp"

namespace sspc::io {

std::vector<std::uint8_t> encode_container_head(const std::string& name, const ContainerHeader& header,
                                                std::span<const std::uint8_t> parameters,
                                                std::span<const std::uint8_t> dictionary,
                                                std::span<const std::uint8_t> metadata,
                                                std::span<const std::uint8_t> attributes) {
  const std::string problem = container_header_problem(header);
  if (!problem.empty()) {
    throw Error(ErrorCode::InvalidArgument, name + ": header " + problem);
  }
  if (parameters.size() > kMaxParametersSize || dictionary.size() > kMaxDictionarySize ||
      metadata.size() > kMaxMetadataSize || attributes.size() > kMaxAttributeBlobSize) {
    throw Error(ErrorCode::LimitExceeded,
                name + ": parameters (" + std::to_string(parameters.size()) +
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
  std::vector<std::uint8_t> head(bytes.begin(), bytes.end());
  for (const std::span<const std::uint8_t> blob : {parameters, dictionary, metadata, attributes})
    head.insert(head.end(), blob.begin(), blob.end());
  return head;
}

TileIndexEntry encode_tile_frame(const std::string& name, const TileFrameInput& tile, bool with_attributes,
                                 std::uint64_t offset, std::vector<std::uint8_t>& frame) {
  const std::string where = name + ": tile " + std::to_string(tile.number) + ": ";
  const std::string problem = bbox_problem(tile.bbox_min, tile.bbox_max);
  if (!problem.empty()) throw Error(ErrorCode::InvalidArgument, where + problem);
  if (tile.point_count > kMaxTilePointCount) {
    throw Error(ErrorCode::LimitExceeded,
                where + std::to_string(tile.point_count) + " points, over the limit " +
                    std::to_string(kMaxTilePointCount));
  }
  if (tile.number >= kMaxTileCount) {
    throw Error(ErrorCode::LimitExceeded,
                where + "over the limit of " + std::to_string(kMaxTileCount) +
                    " tiles");
  }
  if (!with_attributes && !tile.attribute_section.empty())
    throw Error(ErrorCode::InvalidArgument, where + "an attribute section in a file without attributes");
  if (tile.payload.size() > 0xFFFFFFFFu) throw Error(ErrorCode::LimitExceeded, where + "payload over 4 GiB");
  std::array<std::uint8_t, kAttributeFrameHeaderSize> frame_bytes{};
  encode_tile_frame_header(tile.number,
                           std::span<std::uint8_t, kTileFrameHeaderSize>(frame_bytes.data(), kTileFrameHeaderSize));
  store_le<std::uint32_t>(frame_bytes.data() + kTileFrameHeaderSize, static_cast<std::uint32_t>(tile.payload.size()));
  const std::span<const std::uint8_t> frame_header(frame_bytes.data(),
                                                   with_attributes ? kAttributeFrameHeaderSize : kTileFrameHeaderSize);
  Xxh64 hash;
  hash.update(frame_header);
  hash.update(tile.payload);
  std::array<std::uint8_t, 8> section_hash{};
  if (with_attributes) store_le<std::uint64_t>(section_hash.data(), xxh64(tile.attribute_section));

  TileIndexEntry entry;
  entry.bbox_min = tile.bbox_min;
  entry.bbox_max = tile.bbox_max;
  entry.offset = offset;
  entry.size = frame_header.size() + tile.payload.size() + (with_attributes ? tile.attribute_section.size() + 8 : 0);
  entry.point_count = tile.point_count;
  entry.seed_count = tile.seed_count;
  entry.direct_count = tile.direct_count;
  entry.checksum = hash.digest();
  frame.insert(frame.end(), frame_header.begin(), frame_header.end());
  frame.insert(frame.end(), tile.payload.begin(), tile.payload.end());
  if (with_attributes) {
    frame.insert(frame.end(), tile.attribute_section.begin(), tile.attribute_section.end());
    frame.insert(frame.end(), section_hash.begin(), section_hash.end());
  }
  return entry;
}

std::vector<std::uint8_t> encode_container_tail(std::span<const TileIndexEntry> index, std::uint64_t index_offset) {
  std::vector<std::uint8_t> tail(index.size() * kTileIndexEntrySize + kFooterSize);
  for (std::size_t i = 0; i < index.size(); ++i) {
    encode_tile_index_entry(index[i], std::span<std::uint8_t, kTileIndexEntrySize>(
                                          tail.data() + i * kTileIndexEntrySize, kTileIndexEntrySize));
  }
  const std::span<const std::uint8_t> index_bytes(tail.data(), index.size() * kTileIndexEntrySize);
  encode_footer(index_offset, index.size(), xxh64(index_bytes),
                std::span<std::uint8_t, kFooterSize>(tail.data() + index_bytes.size(), kFooterSize));
  return tail;
}

ContainerWriter::ContainerWriter(std::string path, const ContainerHeader& header,
                                 std::span<const std::uint8_t> parameters,
                                 std::span<const std::uint8_t> dictionary,
                                 std::span<const std::uint8_t> metadata,
                                 std::span<const std::uint8_t> attributes)
    : file_(std::move(path)) {
  write_head(header, parameters, dictionary, metadata, attributes);
}

ContainerWriter::ContainerWriter(std::string path) : file_(std::move(path)) {}

void ContainerWriter::write_head(const ContainerHeader& header, std::span<const std::uint8_t> parameters,
                                 std::span<const std::uint8_t> dictionary, std::span<const std::uint8_t> metadata,
                                 std::span<const std::uint8_t> attributes) {
  if (has_head_) throw Error(ErrorCode::Internal, file_.target() + ": the container's head is written already");
  file_.write(encode_container_head(file_.target(), header, parameters, dictionary, metadata, attributes));
  attributes_ = !attributes.empty();
  has_head_ = true;
}

void ContainerWriter::require_head(const char* what) const {
  if (!has_head_) throw Error(ErrorCode::Internal, file_.target() + ": " + what + " before the container's head");
}

ContainerWriter::~ContainerWriter() = default;

std::uint32_t ContainerWriter::append_tile(std::span<const std::uint8_t> payload,
                                           const std::array<double, 3>& bbox_min,
                                           const std::array<double, 3>& bbox_max,
                                           std::uint64_t point_count,
                                           std::uint32_t seed_count,
                                           std::uint32_t direct_count,
                                           std::span<const std::uint8_t> attribute_section) {
  require_head("a tile");
  // encode_tile_frame refuses numbers past kMaxTileCount, far below 2^32.
  const auto number = static_cast<std::uint32_t>(index_.size());
  std::vector<std::uint8_t> frame;
  const TileFrameInput tile{number, payload, bbox_min, bbox_max, point_count, seed_count, direct_count,
                            attribute_section};
  const TileIndexEntry entry = encode_tile_frame(file_.target(), tile, attributes_, file_.bytes_written(), frame);
  file_.write(frame);
  index_.push_back(entry);
  return number;
}

void ContainerWriter::commit() {
  if (file_.committed()) return;
  require_head("the index");
  file_.write(encode_container_tail(index_, file_.bytes_written()));
  file_.commit();
}

}  // namespace sspc::io
