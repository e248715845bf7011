// A scene cut into shares for processes that read it together: the shares
// cover every record once, in order, cut only where a file can start; a
// read of a range of a binary PLY, binary PCD, LAS or LAZ file (at its
// chunks, COPC's too) gives those points of a whole read; text is cut by
// bytes (tests/io/text_lines_test.cpp); binary PLY with lists goes whole.
#include <algorithm>
#include <filesystem>
#include <numeric>

#include "io/multi_file_reader.hpp"
#include "io/point_writer.hpp"
#include "io/scene_share.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

FileExtent records(std::uint64_t n, std::uint64_t step) { return {n, step, {}, false, 0}; }
FileExtent bytes(std::uint64_t n, std::uint64_t estimated = 0) { return {n, 0, {}, true, estimated}; }
FileExtent chunks(std::uint64_t n, std::vector<std::uint64_t> starts) { return {n, 0, std::move(starts), false, 0}; }

// The shares of every part, one after the other, as scene record indices.
std::vector<std::pair<std::uint64_t, std::uint64_t>> runs_of(const std::vector<FileExtent>& files, int parts) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> runs;
  for (int p = 0; p < parts; ++p) {
    std::uint64_t start = 0;
    for (std::size_t f = 0; f < files.size(); ++f) {
      const RecordRange r = scene_share(files, p, parts)[f];
      REQUIRE(r.first <= r.last);
      const FileExtent& e = files[f];
      REQUIRE(r.last <= e.length);
      if (r.size() > 0) runs.emplace_back(start + r.first, start + r.last);
      const bool whole = !e.by_bytes && e.start_step == 0 && e.chunk_starts.empty();
      if (r.size() > 0 && whole) REQUIRE(r == RecordRange{0, e.length});
      if (r.size() > 0 && e.start_step > 0) REQUIRE(r.first % e.start_step == 0);
      if (r.size() > 0 && !e.chunk_starts.empty())
        REQUIRE(std::binary_search(e.chunk_starts.begin(), e.chunk_starts.end(), r.first));
      start += e.length;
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
  const std::vector<FileExtent> files{records(1000, 1), records(250, 0), records(0, 1), records(777, 1),
                                      records(90, 0),   bytes(5000, 120),chunks(300, {0, 7, 100, 260})};
  const std::uint64_t total = 1000 + 250 + 777 + 90 + 5000 + 300;  // the runs cover the files' lengths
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
  CHECK(scene_share({records(100, 1)}, 1, 3)[0] == RecordRange{33, 66});
  CHECK(scene_share({records(100, 16)}, 1, 3)[0] == RecordRange{32, 64});
  // A file read only whole goes to the part its nearer end falls in.
  const std::vector<FileExtent> text{records(60, 0), records(60, 0)};
  CHECK(scene_share(text, 0, 3) == std::vector<RecordRange>{{0, 60}, {0, 0}});
  CHECK(scene_share(text, 1, 3) == std::vector<RecordRange>{{60, 60}, {0, 0}});
  CHECK(scene_share(text, 2, 3) == std::vector<RecordRange>{{60, 60}, {0, 60}});
  // Bytes of text: at any byte; chunks: back to the chunk the cut falls in.
  CHECK(scene_share({bytes(1000)}, 1, 3)[0] == RecordRange{333, 666});
  // A text file weighs its estimated records, not its bytes, against the
  // others: 1000 bytes of 100 lines after 100 records.
  const std::vector<FileExtent> mixed{records(100, 1), bytes(1000, 100)};
  CHECK(scene_share(mixed, 0, 2) == std::vector<RecordRange>{{0, 100}, {0, 0}});
  CHECK(scene_share(mixed, 1, 2) == std::vector<RecordRange>{{100, 100}, {0, 1000}});
  CHECK(scene_share(mixed, 2, 4) == std::vector<RecordRange>{{100, 100}, {0, 500}});
  CHECK(scene_share(mixed, 3, 4) == std::vector<RecordRange>{{100, 100}, {500, 1000}});
  CHECK(scene_share({chunks(300, {0, 7, 100, 260})}, 0, 3)[0] == RecordRange{0, 100});
  CHECK(scene_share({chunks(300, {0, 7, 100, 260})}, 1, 3)[0] == RecordRange{100, 100});
  CHECK(scene_share({chunks(300, {0, 7, 100, 260})}, 2, 3)[0] == RecordRange{100, 300});
  CHECK(scene_share({chunks(300, {0, 7, 100, 260})}, 1, 2)[0] == RecordRange{100, 300});
  test::require_error([] { scene_share({records(10, 1)}, 2, 2); }, ErrorCode::InvalidArgument);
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

TEST_CASE("text, ascii PLY and ascii PCD are cut by bytes, not records", "[io][share]") {
  test::TempDir dir("share-text");
  const PointBlock points = cloud(100);
  write_cloud(dir.file("a.xyz"), points);
  write_cloud(dir.file("b.ply"), points, true);
  write_cloud(dir.file("c.pcd"), points, true);
  for (const std::string& path : {dir.file("a.xyz"), dir.file("b.ply"), dir.file("c.pcd")}) {
    CAPTURE(path);
    const auto reader = open_point_reader(path);
    CHECK(reader->start_step() == 0);
    CHECK(reader->text_bytes() > 0);
    const PointBlock whole = read_all(*open_point_reader(path));
    const std::uint64_t length = reader->text_bytes();
    PointBlock joined;
    for (std::uint64_t k = 0; k < 7; ++k)
      joined.append_all(read_all(*read_range(open_point_reader(path), {length * k / 7, length * (k + 1) / 7})));
    CHECK(joined.xyz == whole.xyz);
    // Records cannot be found by their index.
    test::require_error([&] { open_point_reader(path)->start_at(1); }, ErrorCode::InvalidArgument, path);
  }
}

TEST_CASE("a binary PCD file starts at any record", "[io][share]") {
  test::TempDir dir("share-pcd");
  const PointBlock points = cloud(3000);
  const std::string path = dir.file("a.pcd");
  write_cloud(path, points);
  const PointBlock whole = read_all(*open_point_reader(path));
  REQUIRE(open_point_reader(path)->start_step() == 1);
  for (const RecordRange r : {RecordRange{0, 3000}, RecordRange{1234, 2345}, RecordRange{2999, 3000}})
    CHECK(read_all(*read_range(open_point_reader(path), r)).xyz == xyz_of_range(whole, r));
}

TEST_CASE("COPC starts at its octree nodes' chunks, in file order", "[io][share][copc]") {
  const std::string path = std::string(SSPC_SHARED_DATA) + "/las/lone-star.copc.laz";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return;
  }
  const auto reader = open_point_reader(path);
  CHECK(reader->start_step() == 0);
  const std::vector<std::uint64_t> starts = reader->chunk_starts();
  REQUIRE(starts.size() > 2);
  CHECK(starts.front() == 0);
  CHECK(std::is_sorted(starts.begin(), starts.end()));
  const PointBlock whole = read_all(*open_point_reader(path));
  const std::uint64_t n = whole.size();
  const std::vector<FileExtent> extents = file_extents({path}, {});
  REQUIRE(extents[0].chunk_starts == starts);
  PointBlock joined;
  for (int p = 0; p < 3; ++p) {
    const RecordRange r = scene_share(extents, p, 3)[0];
    CHECK(r.size() < n);
    const PointBlock part = read_all(*read_range(open_point_reader(path), r));
    CHECK(part.xyz == xyz_of_range(whole, r));
    joined.append_all(part);
  }
  CHECK(joined.xyz == whole.xyz);
  test::require_error([&] { read_range(open_point_reader(path), {starts[1] + 1, n}); }, ErrorCode::InvalidArgument,
                      path);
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
