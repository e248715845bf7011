#pragma once
// Shared by the pipeline tests: a cloud written as a PLY file (doubles,
// with its attributes) in a scratch directory, the decoding of the
// containers made from it back into points, and whether two containers
// hold the same coding (with tests/streaming/shuffled_points.hpp, a cloud's
// points in another order).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/container_reader.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/streaming/shuffled_points.hpp"

namespace sspc::test {

struct PointFileFixture {
  ScratchDir dir;
  std::string input = dir.file("in.ply");
  io::PointBlock points;

  PointFileFixture(const std::string& name, io::PointBlock cloud) : dir(name), points(std::move(cloud)) {
    io::PointWriterOptions o;
    o.attributes = points.attributes.fields();
    o.double_precision = true;
    auto writer = io::open_point_writer(input, o);
    writer->write(points);
    writer->commit();
  }

  // The points of container `in` (a name in the directory), as a PLY
  // written and read back.
  io::PointBlock decode(const std::string& in, streaming::DecompressOptions o = {}) const {
    o.input = dir.file(in);
    o.output = dir.file("decoded.ply");
    std::filesystem::remove(o.output);
    streaming::decompress_file(o);
    return io::read_all(*io::open_point_reader(o.output));
  }

  // Every tile of container `in` decoded alone, the tiles' points one after
  // the other: what a full decode must equal.
  io::PointBlock decode_tile_by_tile(const std::string& in) const {
    io::PointBlock joined;
    const auto reader = io::ContainerReader::open_file(dir.file(in));
    for (std::size_t t = 0; t < reader.tile_count(); ++t) {
      streaming::DecompressOptions o;
      o.tiles = std::vector<std::size_t>{t};
      io::PointBlock tile = decode(in, o);
      if (t == 0) joined.set_attribute_fields(tile.attributes.fields());
      joined.append_all(tile);
    }
    return joined;
  }
};

// Whether containers `a` and `b` hold the same coding: the same header,
// parameters, dictionary and attribute plan, and tile by tile the same
// index entry, payload and attribute section. Only the list of the source
// files may differ (their names, and how the points were cut into them).
inline bool same_coding(const std::string& a, const std::string& b) {
  const auto x = io::ContainerReader::open_file(a);
  const auto y = io::ContainerReader::open_file(b);
  const auto same = [](std::span<const std::uint8_t> p, std::span<const std::uint8_t> q) {
    return std::equal(p.begin(), p.end(), q.begin(), q.end());
  };
  if (!(x.header() == y.header())) return false;
  if (!same(x.parameters(), y.parameters()) || !same(x.dictionary(), y.dictionary()) ||
      !same(x.attributes(), y.attributes()) || x.tile_count() != y.tile_count())
    return false;
  for (std::size_t t = 0; t < x.tile_count(); ++t) {
    const io::TileIndexEntry &ex = x.tile(t), &ey = y.tile(t);
    if (ex.point_count != ey.point_count || ex.bbox_min != ey.bbox_min || ex.bbox_max != ey.bbox_max) return false;
    if (x.read_tile_payload(t) != y.read_tile_payload(t)) return false;
    if (x.read_tile_attribute_section(t) != y.read_tile_attribute_section(t)) return false;
  }
  return true;
}

}  // namespace sspc::test
