// A scene cut into shares for processes that read it together: the shares
// cover every record once, in order, cut only where a file can start; a
// read of a range of a binary PLY, LAS or LAZ file (at its chunks) gives
// those points of a whole read; text and ascii PLY only go whole.
#include <numeric>

#include "io/multi_file_reader.hpp"
#include "io/point_writer.hpp"
#include "io/scene_share.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

// The shares of every part, one after the other, as scene record indices.
std::vector<std::pair<std::uint64_t, std::uint64_t>> runs_of(const std::vector<FileExtent>& files, int parts) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> runs;
  for (int p = 0; p < parts; ++p) {
    std::uint64_t start = 0;
    for (std::size_t f = 0; f < files.size(); ++f) {
      const RecordRange r = scene_share(files, p, parts)[f];
      REQUIRE(r.first <= r.last);
      REQUIRE(r.last <= files[f].points);
      if (r.size() > 0) runs.emplace_back(start + r.first, start + r.last);
      if (r.size() > 0 && files[f].start_step == 0) REQUIRE(r == RecordRange{0, files[f].points});
      if (r.size() > 0 && files[f].start_step > 0) REQUIRE(r.first % files[f].start_step == 0);
      start += files[f].points;
    }
  }
  return runs;
}

PointBlock cloud(std::size_t n) {
  PointBlock b;
  test::Rng rng(7);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) b.xyz.push_back(rng.uniform(-10, 10));
  return b;
}

void write_cloud(const std::string& path, const PointBlock& points, bool ascii = false) {
  PointWriterOptions o;
  o.ascii = ascii;
  o.double_precision = true;
  auto w = open_point_writer(path, o);
  w->write(points);
  w->commit();
}

std::vector<double> xyz_of_range(const PointBlock& all, RecordRange r) {
  return {all.xyz.begin() + static_cast<std::ptrdiff_t>(3 * r.first),
          all.xyz.begin() + static_cast<std::ptrdiff_t>(3 * r.last)};
}

}  // namespace

TEST_CASE("scene shares cover every record once, in part order", "[io][share]") {
  const std::vector<FileExtent> files{{1000, 1}, {250, 0}, {0, 1}, {777, 1}, {90, 0}};
  const std::uint64_t total = 1000 + 250 + 777 + 90;
  for (int parts : {1, 2, 3, 5, 8, 40}) {
    CAPTURE(parts);
    const auto runs = runs_of(files, parts);
    std::uint64_t next = 0;
    for (const auto& [first, last] : runs) {
      REQUIRE(first == next);
      next = last;
    }
    CHECK(next == total);
  }
  // Cut at k x total / parts, moved back to a start a file allows.
  CHECK(scene_share({{100, 1}}, 1, 3)[0] == RecordRange{33, 66});
  CHECK(scene_share({{100, 16}}, 1, 3)[0] == RecordRange{32, 64});
  // A file read only whole goes to the part its nearer end falls in.
  const std::vector<FileExtent> text{{60, 0}, {60, 0}};
  CHECK(scene_share(text, 0, 3) == std::vector<RecordRange>{{0, 60}, {0, 0}});
  CHECK(scene_share(text, 1, 3) == std::vector<RecordRange>{{60, 60}, {0, 0}});
  CHECK(scene_share(text, 2, 3) == std::vector<RecordRange>{{60, 60}, {0, 60}});
  test::require_error([] { scene_share({{10, 1}}, 2, 2); }, ErrorCode::InvalidArgument);
}

TEST_CASE("a range of a binary PLY or LAS file reads those points of a whole read", "[io][share]") {
  test::TempDir dir("share");
  const PointBlock points = cloud(5000);
  for (const char* name : {"a.ply", "a.las"}) {
    CAPTURE(name);
    const std::string path = dir.file(name);
    write_cloud(path, points);
    const PointBlock whole = read_all(*open_point_reader(path));
    REQUIRE(whole.size() == 5000);
    REQUIRE(open_point_reader(path)->start_step() == 1);
    for (const RecordRange r : {RecordRange{0, 5000}, RecordRange{1234, 4321}, RecordRange{4999, 5000},
                                RecordRange{5000, 5000}}) {
      auto reader = read_range(open_point_reader(path), r);
      CHECK(reader->point_count() == r.size());
      PointBlock got;
      PointBlock block;
      while (reader->read(block, 777) > 0) got.append_all(block);
      CHECK(got.xyz == xyz_of_range(whole, r));
    }
    test::require_error([&] { read_range(open_point_reader(path), {10, 5001}); }, ErrorCode::InvalidArgument, path);
  }
}

TEST_CASE("a LAZ file starts at its chunks; a range of chunks reads those points of a whole read", "[io][share]") {
  test::TempDir dir("share-laz");
  const std::size_t n = 2 * 50000 + 1234;  // two chunks of the writer's size and a short last one
  const PointBlock points = cloud(n);
  const std::string path = dir.file("a.laz");
  write_cloud(path, points);
  const PointBlock whole = read_all(*open_point_reader(path));
  REQUIRE(whole.size() == n);
  REQUIRE(open_point_reader(path)->start_step() == 50000);
  for (const RecordRange r : {RecordRange{50000, n}, RecordRange{0, 50000}, RecordRange{100000, 100007}}) {
    auto reader = read_range(open_point_reader(path), r);
    CHECK(read_all(*reader).xyz == xyz_of_range(whole, r));
  }
  test::require_error([&] { read_range(open_point_reader(path), {1, n}); }, ErrorCode::InvalidArgument, path);
}

TEST_CASE("text and ascii PLY start only at their first record", "[io][share]") {
  test::TempDir dir("share-text");
  const PointBlock points = cloud(100);
  write_cloud(dir.file("a.xyz"), points);
  write_cloud(dir.file("b.ply"), points, true);
  for (const std::string& path : {dir.file("a.xyz"), dir.file("b.ply")}) {
    CAPTURE(path);
    CHECK(open_point_reader(path)->start_step() == 0);
    CHECK(read_range(open_point_reader(path), {0, 100})->point_count() == 100);
    PointBlock none;
    CHECK(read_range(open_point_reader(path), {100, 100})->read(none, 10) == 0);
    test::require_error([&] { read_range(open_point_reader(path), {1, 100}); }, ErrorCode::InvalidArgument, path);
  }
}

TEST_CASE("the shares of a scene of several files read, in part order, the scene", "[io][share]") {
  test::TempDir dir("share-scene");
  const PointBlock points = cloud(3000);
  PointBlock first, second, third;
  for (std::size_t i = 0; i < 3000; ++i) (i < 1200 ? first : i < 1500 ? second : third).append(points, i);
  write_cloud(dir.file("c.ply"), first);
  write_cloud(dir.file("d.xyz"), second);
  write_cloud(dir.file("e.las"), third);
  const std::vector<std::string> paths{dir.file("e.las"), dir.file("c.ply"), dir.file("d.xyz")};
  const PointBlock whole = read_all(*open_scene_reader(paths, AttributeSelection(std::vector<std::string>{})));
  std::vector<std::string> sorted = paths;
  sort_scene_inputs(sorted);
  const std::vector<FileExtent> extents = file_extents(sorted, {});
  for (int parts : {2, 3, 7}) {
    CAPTURE(parts);
    PointBlock joined;
    for (int p = 0; p < parts; ++p) {
      auto reader = open_scene_share(paths, AttributeSelection(std::vector<std::string>{}), scene_share(extents, p, parts));
      joined.append_all(read_all(*reader));
    }
    CHECK(joined.xyz == whole.xyz);
  }
}

}  // namespace sspc::io
