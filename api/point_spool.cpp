#include "api/point_spool.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "api/conversions.hpp"
#include "io/point_writer.hpp"
#include "sspc/error.hpp"

namespace sspc::api {

namespace {

// Points per block written: a few MB of doubles at a time.
constexpr std::size_t kSpoolBlockPoints = std::size_t{1} << 16;

std::vector<io::AttributeField> fields_of(const PointsView& points) {
  std::vector<io::AttributeField> fields;
  for (const AttributeView& a : points.attributes) {
    if (!a.values && points.count > 0)
      throw Error(ErrorCode::InvalidArgument, "attribute " + a.name + ": no values");
    fields.push_back(io::make_attribute_field(a.name, scalar_type(a.type)));
    for (std::size_t f = 0; f + 1 < fields.size(); ++f)
      if (fields[f].name == fields.back().name)
        throw Error(ErrorCode::InvalidArgument, "attributes " + points.attributes[f].name + " and " + a.name +
                                                    " are both named " + fields.back().name);
  }
  return fields;
}

// Whether every coordinate is a float exactly (as when read from a float
// file): the spool then holds floats, half the bytes to write and read
// three times, and the same values.
bool floats_hold(const double* xyz, std::size_t values) {
  for (std::size_t i = 0; i < values; ++i)
    if (static_cast<double>(static_cast<float>(xyz[i])) != xyz[i] && !std::isnan(xyz[i])) return false;
  return true;
}

}  // namespace

PointSpool::PointSpool(const PointsView& points, const std::string& parent)
    : dir_(parent, "sspc-points-"), path_(dir_.path() + "/points.ply") {
  if (!points.xyz && points.count > 0) throw Error(ErrorCode::InvalidArgument, "points: no coordinates");
  io::PointWriterOptions options;
  options.double_precision = !floats_hold(points.xyz, 3 * points.count);
  options.point_count = points.count;
  options.attributes = fields_of(points);
  const auto writer = io::open_point_writer(path_, options);
  io::PointBlock block;
  block.set_attribute_fields(options.attributes);
  for (std::size_t first = 0; first < points.count; first += kSpoolBlockPoints) {
    const std::size_t n = std::min(kSpoolBlockPoints, points.count - first);
    block.xyz.assign(points.xyz + 3 * first, points.xyz + 3 * (first + n));
    block.attributes.resize(n);
    for (std::size_t f = 0; f < points.attributes.size(); ++f) {
      const std::size_t width = io::scalar_size(options.attributes[f].type);
      std::memcpy(block.attributes.column(f).data(),
                  static_cast<const std::uint8_t*>(points.attributes[f].values) + first * width, n * width);
    }
    writer->write(block);
  }
  writer->commit();
}

}  // namespace sspc::api
