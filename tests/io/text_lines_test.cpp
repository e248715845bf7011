// Where a share of a text file begins: the first line start at or after a
// byte offset, after the header; and reads of consecutive byte ranges of
// XYZ, CSV, ascii PLY and ascii PCD files that give, one after the other,
// the points of a whole read, wherever the cuts fall (inside "\r\n", a
// comment, a blank line, a number, at the end of a file without a final
// newline).
#include <string>

#include "io/byte_source.hpp"
#include "io/point_format.hpp"
#include "io/scene_share.hpp"
#include "io/text_lines.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

std::shared_ptr<const ByteSource> text(const std::string& s) {
  return memory_source(std::vector<std::uint8_t>(s.begin(), s.end()), "text");
}

// Every point a read of `reader` gives.
PointBlock everything(PointReader& reader) {
  PointBlock all, block;
  all.set_attribute_fields(reader.attribute_fields());
  while (reader.read(block, 3) > 0) all.append_all(block);
  return all;
}

}  // namespace

TEST_CASE("line starts: the first at or after an offset, never before the data", "[io][text]") {
  // Bytes: "hdr\r\n" 0-4, "1 2\r\n" 5-9, "# comment\r\n" 10-20, "\r\n"
  // 21-22, "3 4" 23-25.
  const auto s = text("hdr\r\n1 2\r\n# comment\r\n\r\n3 4");
  const ByteSource& src = *s;
  // Before or at the data: the data's first byte.
  CHECK(line_start_at_or_after(src, 5, 0) == 5);
  CHECK(line_start_at_or_after(src, 5, 5) == 5);
  // Inside "\r\n": the line starts after its "\n".
  CHECK(line_start_at_or_after(src, 5, 9) == 10);
  CHECK(line_start_at_or_after(src, 5, 10) == 10);
  // Inside a comment: the next line.
  CHECK(line_start_at_or_after(src, 5, 13) == 21);
  // A blank line is a line.
  CHECK(line_start_at_or_after(src, 5, 22) == 23);
  // The last line has no newline: nothing starts after it; at or past the
  // end, the end.
  CHECK(line_start_at_or_after(src, 5, 24) == 26);
  CHECK(line_start_at_or_after(src, 5, 26) == 26);
  CHECK(line_start_at_or_after(src, 5, 1000) == 26);
  // Offsets from the data's start.
  CHECK(lines_starting_in(src, 5, 4, 17) == LineSpan{10, 23});
  CHECK(lines_starting_in(src, 5, 8, 8) == LineSpan{21, 21});
  CHECK(lines_starting_in(src, 5, 0, 21) == LineSpan{5, 26});
  // A data offset past the end.
  CHECK(line_start_at_or_after(*text("abc"), 9, 0) == 3);
}

TEST_CASE("line starts: found past a read buffer's length", "[io][text]") {
  std::string s(200000, 'x');
  s += "\n1 2 3\n";
  const auto src = text(s);
  CHECK(line_start_at_or_after(*src, 0, 1) == 200001);
  CHECK(line_start_at_or_after(*src, 0, 200001) == 200001);
  CHECK(line_start_at_or_after(*src, 0, 200002) == s.size());
}

TEST_CASE("text cut by bytes: two shares at every cut read the whole read's points", "[io][text][share]") {
  test::TempDir dir("text-cut");
  const std::vector<std::pair<std::string, std::string>> files{
      {"a.xyz", "# made by hand\r\n1 2 3\r\n4 5 6\r\n\r\n# between\r\n7 8 9\r\n-1 -2 -3"},
      {"b.csv", "x,y,z,intensity\n1.5,2,3,10\n// note\n4,5,6,11\n\n7,8,9,12\n10,11,12,13\n"},
      {"c.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\r\n1 2 3\r\n\r\n4 5 6\r\n7 8 9\r\n10 11 12"},
      {"d.pcd",
       "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n1 2 3\n4 5 6\n\n7 8 9\r\n10 11 12\n"}};
  for (const auto& [name, body] : files) {
    CAPTURE(name);
    const std::string path = dir.file(name);
    test::write_bytes(path, std::vector<std::uint8_t>(body.begin(), body.end()));
    const PointBlock whole = read_all(*open_point_reader(path));
    REQUIRE(whole.size() == 4);
    PointReaderOptions uncounted;
    uncounted.count_text_points = false;
    const std::uint64_t bytes = open_point_reader(path, uncounted)->text_bytes();
    REQUIRE(bytes > 0);
    REQUIRE(file_extents({path}, {}).front().by_bytes);
    for (std::uint64_t cut = 0; cut <= bytes; ++cut) {
      CAPTURE(cut);
      auto before = read_range(open_point_reader(path, uncounted), {0, cut});
      auto after = read_range(open_point_reader(path, uncounted), {cut, bytes});
      CHECK(before->point_count() == 0);  // not known before the read
      PointBlock joined = everything(*before);
      joined.append_all(everything(*after));
      REQUIRE(joined.xyz == whole.xyz);
      REQUIRE(joined.attributes.size() == whole.attributes.size());
      for (std::size_t f = 0; f < whole.attributes.field_count(); ++f)
        for (std::size_t i = 0; i < whole.size(); ++i)
          REQUIRE(joined.attributes.get(f, i) == whole.attributes.get(f, i));
    }
    test::require_error([&] { read_range(open_point_reader(path, uncounted), {0, bytes + 1}); },
                        ErrorCode::InvalidArgument, path);
  }
}

TEST_CASE("text cut by bytes: a bad line in a share is named by its byte offset", "[io][text][share]") {
  test::TempDir dir("text-bad");
  const std::string body = "1 2 3\n4 5 6\n7 x 9\n";
  const std::string path = dir.file("bad.xyz");
  test::write_bytes(path, std::vector<std::uint8_t>(body.begin(), body.end()));
  PointReaderOptions uncounted;
  uncounted.count_text_points = false;
  auto share = read_range(open_point_reader(path, uncounted), {7, 18});
  test::require_error([&] { everything(*share); }, ErrorCode::Corrupted, "the line at byte offset 12");
}

TEST_CASE("an ascii PLY with records after its vertices is read only whole", "[io][text][share]") {
  test::TempDir dir("text-faces");
  const std::string body =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string path = dir.file("faces.ply");
  test::write_bytes(path, std::vector<std::uint8_t>(body.begin(), body.end()));
  // A byte cut could not tell a face line from a vertex line.
  const auto reader = open_point_reader(path);
  CHECK(reader->text_bytes() == 0);
  CHECK(reader->start_step() == 0);
  const FileExtent extent = file_extents({path}, {}).front();
  CHECK_FALSE(extent.by_bytes);
  CHECK(extent.length == 3);
  CHECK(scene_share({extent}, 0, 2)[0] == RecordRange{0, 0});
  CHECK(scene_share({extent}, 1, 2)[0] == RecordRange{0, 3});
  CHECK(read_all(*read_range(open_point_reader(path), {0, 3})).size() == 3);
  test::require_error([&] { open_point_reader(path)->read_text_bytes(0, 5); }, ErrorCode::InvalidArgument, path);
}

}  // namespace sspc::io

namespace sspc::io {
namespace {

// An ascii PLY and an ascii PCD that declare 4 records, with `lines` of
// them (a blank line and "\r\n" among them; the last without its newline
// when `open_end`).
std::vector<std::pair<std::string, std::string>> declaring_files(int lines, bool open_end) {
  std::string body;
  // Lines long enough that the file is not too short for 4 at opening.
  for (int i = 0; i < lines; ++i)
    body += std::to_string(i) + ".25 " + std::to_string(2 * i) + ".5 1.0" + (i == 1 ? "\r\n\n" : "\n");
  if (open_end) body.pop_back();
  return {{"short.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n" + body},
          {"short.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\n"
                        "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n" + body}};
}

}  // namespace

TEST_CASE("text short of its declared records: its shares' counts give the whole read's error", "[io][text][share]") {
  test::TempDir dir("text-short");
  for (const bool open_end : {false, true}) {
    for (const auto& [name, body] : declaring_files(3, open_end)) {
      CAPTURE(name, open_end);
      const std::string path = dir.file(name);
      test::write_bytes(path, std::vector<std::uint8_t>(body.begin(), body.end()));
      std::string whole_error;
      try {
        read_all(*open_point_reader(path));
      } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::Truncated);
        whole_error = e.what();
      }
      REQUIRE_THAT(whole_error, Catch::Contains("file ends after 3 of 4"));
      const FileExtent extent = file_extents({path}, {}).front();
      REQUIRE(extent.declared);
      CHECK(extent.declared->records == 4);
      PointReaderOptions uncounted;
      uncounted.count_text_points = false;
      const auto source = open_file_source(path);
      const std::uint64_t data_begin = source->size() - extent.length;
      for (std::uint64_t cut = 0; cut <= extent.length; ++cut) {
        CAPTURE(cut);
        std::uint64_t found = 0, newlines = 0;
        for (const RecordRange range : {RecordRange{0, cut}, RecordRange{cut, extent.length}}) {
          found += everything(*read_range(open_point_reader(path, uncounted), range)).size();
          newlines += newlines_in(*source, data_begin + range.first, data_begin + range.last);
        }
        CHECK(found == 3);
        const Error shares_error =
            lines_end_early(path, end_line(*source, data_begin, newlines), found, *extent.declared);
        CHECK(std::string(shares_error.what()) == whole_error);
        CHECK(shares_error.code() == ErrorCode::Truncated);
      }
    }
  }
}

TEST_CASE("text past its declared records: a whole read stops at the count, shares end there", "[io][text][share]") {
  test::TempDir dir("text-long");
  for (const auto& [name, body] : declaring_files(6, false)) {
    CAPTURE(name);
    const std::string path = dir.file(name);
    test::write_bytes(path, std::vector<std::uint8_t>(body.begin(), body.end()));
    // One process reads the records the header declares and no more.
    const PointBlock whole = read_all(*open_point_reader(path));
    REQUIRE(whole.size() == 4);
    const FileExtent extent = file_extents({path}, {}).front();
    PointReaderOptions uncounted;
    uncounted.count_text_points = false;
    for (std::uint64_t cut = 0; cut <= extent.length; ++cut) {
      CAPTURE(cut);
      RecordRange before{0, cut}, after{cut, extent.length};
      // Each share alone holds at most the declared count.
      const std::uint64_t first = everything(*read_range(open_point_reader(path, uncounted), before)).size();
      CHECK(first <= 4);
      // The share after the first ends where the declared records do.
      after.most = 4 - first;
      PointBlock joined = everything(*read_range(open_point_reader(path, uncounted), before));
      joined.append_all(everything(*read_range(open_point_reader(path, uncounted), after)));
      REQUIRE(joined.xyz == whole.xyz);
    }
  }
}

}  // namespace sspc::io
