#include "engine/codec/tile_header.hpp"

#include <cmath>
#include <cstdint>

#include "error/error.hpp"

namespace sspc::engine {

namespace {

bool finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void write_vector(ByteWriter& w, const std::array<double, 3>& v) {
  for (double x : v) w.write_f64(x);
}

std::array<double, 3> read_vector(ByteReader& r) {
  std::array<double, 3> v{};
  for (double& x : v) x = r.read_f64();
  return v;
}

}  // namespace

std::string tile_header_problem(const TileHeader& h) {
  if (!finite(h.origin)) return "origin is not finite";
  if (!finite(h.region_min) || !finite(h.region_max)) return "region is not finite";
  for (int a = 0; a < 3; ++a)
    if (h.region_min[a] > h.region_max[a]) return "region is inverted";
  if (h.radius_scale < kMinRadiusScale || h.radius_scale > kMaxRadiusScale)
    return "radius scale " + std::to_string(h.radius_scale) + " is outside " + std::to_string(kMinRadiusScale) +
           ".." + std::to_string(kMaxRadiusScale);
  return {};
}

void write_tile_header(ByteWriter& w, const TileHeader& header, TileHeaderLayout layout) {
  const std::string problem = tile_header_problem(header);
  if (!problem.empty()) throw Error(ErrorCode::InvalidArgument, "tile header: " + problem);
  if (layout == TileHeaderLayout::Fixed && header.radius_scale != 0)
    throw Error(ErrorCode::InvalidArgument, "tile header: this layout has no radius scale");
  write_vector(w, header.origin);
  write_vector(w, header.region_min);
  write_vector(w, header.region_max);
  if (layout == TileHeaderLayout::WithRadiusScale) w.write_u8(static_cast<std::uint8_t>(header.radius_scale));
}

TileHeader read_tile_header(ByteReader& r, TileHeaderLayout layout) {
  TileHeader h;
  h.origin = read_vector(r);
  h.region_min = read_vector(r);
  h.region_max = read_vector(r);
  if (layout == TileHeaderLayout::WithRadiusScale) h.radius_scale = static_cast<std::int8_t>(r.read_u8());
  const std::string problem = tile_header_problem(h);
  if (!problem.empty()) throw Error(ErrorCode::Corrupted, r.context() + ": tile header: " + problem);
  return h;
}

TileHeader read_tile_header(std::span<const std::uint8_t> payload, TileHeaderLayout layout,
                            const std::string& context) {
  tile_streams_part(payload, layout, context);  // Truncated when shorter than a header
  ByteReader head(payload.first(tile_header_size(layout)), context);
  return read_tile_header(head, layout);
}

std::span<const std::uint8_t> tile_streams_part(std::span<const std::uint8_t> payload, TileHeaderLayout layout,
                                                const std::string& context) {
  const std::size_t head = tile_header_size(layout);
  if (payload.size() < head)
    throw Error(ErrorCode::Truncated, context + ": payload of " + std::to_string(payload.size()) +
                                          " bytes is shorter than its " + std::to_string(head) +
                                          "-byte tile header");
  return payload.subspan(head);
}

}  // namespace sspc::engine
