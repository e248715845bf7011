#include "sspc/container.hpp"

#include <vector>

#include "api/conversions.hpp"
#include "engine/codec/codec_parameters.hpp"
#include "io/attribute_blob.hpp"
#include "io/container_reader.hpp"
#include "streaming/tile_reading.hpp"

namespace sspc {

namespace {

ContainerInfo info_of(const io::ContainerReader& reader) {
  ContainerInfo info;
  info.version = reader.version();
  info.file_bytes = reader.file_size();
  info.input_points = reader.header().input_point_count;
  info.bbox = api::box_of(reader.header().bbox_min, reader.header().bbox_max);
  info.tiles = reader.tile_count();
  const engine::CodecParameters params = streaming::file_parameters(reader);
  info.radius = params.radius;
  info.target_error = params.target_error;
  if (params.input_spacing > 0) info.input_spacing = params.input_spacing;
  if (params.error_bound) info.max_error = params.direct_error;
  info.keep_points = params.kept_points;
  if (!reader.attributes().empty())
    for (const io::StoredAttribute& s : io::parse_attribute_blob(reader.attributes(), reader.name()))
      info.attributes.push_back({s.field.name, api::value_type(s.field.type),
                                 s.field.kind == io::AttributeKind::Continuous, s.step});
  return info;
}

}  // namespace

Container::Container(std::string path) : path_(std::move(path)) {
  const io::ContainerReader reader = io::ContainerReader::open_file(path_);
  info_ = info_of(reader);
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const io::TileIndexEntry& e = reader.tile(t);
    tiles_.push_back({t, api::box_of(e.bbox_min, e.bbox_max), e.point_count, e.seed_count, e.direct_count, e.size});
  }
}

PointCloud Container::query(const Box& box, DecodeRequest request) const {
  request.box = box;
  return decompress(path_, request);
}

PointCloud Container::decode_tiles(const std::vector<std::size_t>& tiles, DecodeRequest request) const {
  request.tiles = tiles;
  return decompress(path_, request);
}

PointCloud Container::decode(const DecodeRequest& request, DecodeSummary* summary) const {
  return decompress(path_, request, summary);
}

}  // namespace sspc
