// One ordered file from the runs of several ranks: rank 0's run written
// through the ordered output, the others' as exact PLY parts appended in
// rank order, give the bytes one writer of all the points gives, in LAS
// (with a frame and categorical attributes) and in float PLY.
#include <catch2/catch.hpp>
#include <filesystem>

#include "error/error.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "streaming/rank_parts.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::io::AttributeField;
using sspc::io::AttributeKind;
using sspc::io::ScalarType;

// Points i in [first, last) of a small scan line with intensity and class.
sspc::io::PointBlock run(std::size_t first, std::size_t last, const std::vector<AttributeField>& fields) {
  sspc::io::PointBlock b;
  b.set_attribute_fields(fields);
  for (std::size_t i = first; i < last; ++i) {
    const double t = static_cast<double>(i);
    b.xyz.insert(b.xyz.end(), {100 + 0.37 * t, 200 + 0.011 * t * t, 3 + 0.5 * (i % 7)});
  }
  b.attributes.resize(last - first);
  for (std::size_t i = first; i < last; ++i) {
    b.attributes.set(0, i - first, static_cast<double>((i * 37) % 65536));
    b.attributes.set(1, i - first, static_cast<double>(i % 5));
  }
  return b;
}

}  // namespace

TEST_CASE("rank parts appended in order give the bytes of one writer", "[streaming][mpi][parts]") {
  const std::vector<AttributeField> fields = {{"intensity", ScalarType::U16, AttributeKind::Continuous},
                                              {"classification", ScalarType::U8, AttributeKind::Categorical}};
  sspc::io::SourceMetadata frame;
  frame.format = sspc::io::PointFormat::Las;
  frame.las = sspc::io::LasFrame{};
  frame.las->scale = {0.01, 0.01, 0.01};
  const std::size_t cuts[] = {0, 700, 700, 1900, 2500};  // rank 1 has no tile
  for (const char* ext : {".las", ".ply"}) {
    CAPTURE(ext);
    sspc::test::ScratchDir dir(std::string("rank-parts") + (ext + 1));
    sspc::io::PointWriterOptions options;
    options.attributes = fields;
    options.metadata = &frame;
    {
      const auto whole = sspc::io::open_point_writer(dir.file(std::string("whole") + ext), options);
      whole->write(run(0, 2500, fields));
      whole->commit();
    }
    std::vector<std::string> parts;
    for (int rank = 1; rank < 4; ++rank) {
      parts.push_back(sspc::streaming::rank_part_path(dir.file(""), rank));
      if (cuts[rank] == cuts[rank + 1]) continue;
      const auto part = sspc::io::open_point_writer(parts.back(), sspc::streaming::rank_part_options(options));
      part->write(run(cuts[rank], cuts[rank + 1], fields));
      part->commit();
    }
    sspc::streaming::OrderedOutput ordered;
    {
      const auto own = ordered.open(dir.file(std::string("ordered") + ext), options);
      own->write(run(0, cuts[1], fields));
      own->commit();  // rank 0's run is done; the file is not written yet
    }
    CHECK_FALSE(std::filesystem::exists(dir.file(std::string("ordered") + ext)));
    CHECK(ordered.finish(parts, {}) == 2500 - cuts[1]);
    CHECK(ordered.points_written() == 2500);
    CHECK(sspc::test::same_file_bytes(dir.file(std::string("ordered") + ext), dir.file(std::string("whole") + ext)));
  }
}

TEST_CASE("rank parts refuse what PLY cannot carry exactly", "[streaming][mpi][parts]") {
  sspc::io::PointWriterOptions options;
  options.attributes = {{"big", ScalarType::U64, AttributeKind::Categorical}};
  sspc::test::require_error([&] { sspc::streaming::rank_part_options(options); }, sspc::ErrorCode::InvalidArgument,
                             "attribute big is a 64-bit integer");
}

TEST_CASE("an ordered output destroyed unfinished writes nothing", "[streaming][mpi][parts]") {
  sspc::test::ScratchDir dir("rank-parts-unfinished");
  const std::string path = dir.file("out.ply");
  {
    sspc::streaming::OrderedOutput ordered;
    const auto own = ordered.open(path, {});
    sspc::io::PointBlock b;
    b.xyz = {1, 2, 3};
    own->write(b);
    own->commit();
  }
  CHECK(dir.entries().empty());
}
