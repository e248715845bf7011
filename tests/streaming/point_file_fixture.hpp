#pragma once
// Shared by the pipeline tests: a cloud written as a PLY file (doubles,
// with its attributes) in a scratch directory, and the decoding of the
// containers made from it back into points.
#include <filesystem>
#include <string>

#include "io/container_reader.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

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

}  // namespace sspc::test
