// Every check of the container reader, each provoked alone: the bytes of a
// valid file are patched, and the checksums that cover the patch are
// recomputed so that the intended check is the one that fires.
#include <cmath>
#include <limits>

#include "container_test_support.hpp"
#include "io/container_reader.hpp"

namespace sspc::io {
namespace {

using namespace test;

class Fixture {
 public:
  Fixture() : dir_("container-validation") {
    valid_ = build_container(dir_, sample_header(), {1, 2, 3}, {0xD0, 0xD1}, sample_tiles());
  }
  std::vector<std::uint8_t> bytes() const { return valid_; }

 private:
  TempDir dir_;
  std::vector<std::uint8_t> valid_;
};

void require_open_error(const std::vector<std::uint8_t>& bytes, ErrorCode code,
                        std::string_view fragment) {
  require_error([&] { ContainerReader::from_bytes(bytes, "bad.sspc"); }, code, fragment);
  require_error([&] { ContainerReader::from_bytes(bytes, "bad.sspc"); }, code,
                "bad.sspc: byte offset ");
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("the unpatched fixture is valid", "[io][container][validation]") {
  const Fixture f;
  const ContainerReader r = ContainerReader::from_bytes(f.bytes());
  CHECK(r.tile_count() == 3);
  const Layout l(f.bytes());
  CHECK(l.data_offset == 133);
  CHECK(l.index_offset == 168);
  CHECK(f.bytes().size() == 464);
}

TEST_CASE("short files and blobs past the end are Truncated", "[io][container][validation]") {
  const Fixture f;
  auto bytes = f.bytes();
  bytes.resize(kFileHeaderSize + kFooterSize - 1);
  require_open_error(bytes, ErrorCode::Truncated, "too short");
  require_open_error({}, ErrorCode::Truncated, "too short");

  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 108, 400);  // dictionary runs past the end
  require_open_error(bytes, ErrorCode::Truncated, "header declares blobs of 3 + 400 + 0 bytes");
}

TEST_CASE("header identity checks", "[io][container][validation]") {
  const Fixture f;
  auto bytes = f.bytes();
  bytes[5] = 0x0A;  // CR LF rewritten as LF LF
  require_open_error(bytes, ErrorCode::Corrupted, "bad magic");

  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 8, 7);
  fix_header_checksum(bytes);
  require_open_error(bytes, ErrorCode::VersionUnsupported, "byte offset 8: format version 7");

  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 8, 6);  // version 6 has attributes: an empty blob cannot be
  fix_header_checksum(bytes);
  require_open_error(bytes, ErrorCode::Corrupted, "a version 6 file without an attribute blob");

  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 8, 1);  // tiles without their header and region
  fix_header_checksum(bytes);
  require_open_error(bytes, ErrorCode::VersionUnsupported, "byte offset 8: format version 1");
}

TEST_CASE("blob sizes over the limits are LimitExceeded", "[io][container][validation]") {
  const Fixture f;
  auto bytes = f.bytes();
  patch<std::uint32_t>(bytes, 104, kMaxParametersSize + 1);
  require_open_error(bytes, ErrorCode::LimitExceeded, "byte offset 104: parameters blob");
  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 108, kMaxDictionarySize + 1);
  require_open_error(bytes, ErrorCode::LimitExceeded, "byte offset 108: dictionary blob");
}

TEST_CASE("the metadata size and the reserved header field are checked", "[io][container][validation]") {
  const Fixture f;
  auto bytes = f.bytes();
  patch<std::uint32_t>(bytes, 112, kMaxMetadataSize + 1);
  require_open_error(bytes, ErrorCode::LimitExceeded, "byte offset 112: metadata blob");
  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 112, 400);
  require_open_error(bytes, ErrorCode::Truncated, "header declares blobs of 3 + 2 + 400 bytes");
  bytes = f.bytes();
  patch<std::uint32_t>(bytes, 116, 1);
  fix_header_checksum(bytes);
  require_open_error(bytes, ErrorCode::Corrupted, "byte offset 116: reserved header field");
}

TEST_CASE("a wrong header checksum is ChecksumMismatch", "[io][container][validation]") {
  const Fixture f;
  for (std::size_t at : {std::size_t{20}, std::size_t{96}, std::size_t{120},
                         std::size_t{129}, std::size_t{132}}) {
    CAPTURE(at);
    auto bytes = f.bytes();
    bytes[at] ^= 0x01;
    require_open_error(bytes, ErrorCode::ChecksumMismatch, "byte offset 120: header checksum");
  }
}

TEST_CASE("header field checks are Corrupted", "[io][container][validation]") {
  const Fixture f;
  const auto patched = [&](std::size_t offset, auto value) {
    auto bytes = f.bytes();
    patch(bytes, offset, value);
    fix_header_checksum(bytes);
    return bytes;
  };
  require_open_error(patched(12, std::uint32_t{1}), ErrorCode::Corrupted, "reserved flag bits");
  require_open_error(patched(12, std::uint32_t{0x80000000}), ErrorCode::Corrupted,
                     "reserved flag bits");
  for (double scale : {0.0, -1.0, kNan, kInf}) {
    CAPTURE(scale);
    require_open_error(patched(40, scale), ErrorCode::Corrupted, "scale");
  }
  require_open_error(patched(16, kInf), ErrorCode::Corrupted, "origin is not finite");
  require_open_error(patched(48, kNan), ErrorCode::Corrupted, "bounding box x is not finite");
  require_open_error(patched(88, -kInf), ErrorCode::Corrupted, "bounding box z is not finite");
  require_open_error(patched(56, 5.5), ErrorCode::Corrupted, "inverted in y");
}

TEST_CASE("footer checks", "[io][container][validation]") {
  const Fixture f;
  const Layout l(f.bytes());
  auto bytes = f.bytes();
  bytes.back() = 'F';
  require_open_error(bytes, ErrorCode::Corrupted, "no footer magic");
  bytes = f.bytes();
  bytes.pop_back();  // cut short: the footer is not where it should be
  require_open_error(bytes, ErrorCode::Corrupted, "no footer magic");

  bytes = f.bytes();
  patch<std::uint32_t>(bytes, l.footer_offset + 24, 1);
  require_open_error(bytes, ErrorCode::Corrupted, "reserved footer field");

  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset + 8, kMaxTileCount + 1);
  require_open_error(bytes, ErrorCode::LimitExceeded, "16777217 tiles");

  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset, 132);  // inside the dictionary
  require_open_error(bytes, ErrorCode::Corrupted, "overlaps the header and blobs");

  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset + 8, 4);  // 4 entries do not fit
  require_open_error(bytes, ErrorCode::Truncated, "runs past the end of the file");
  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset, l.footer_offset + 1);
  require_open_error(bytes, ErrorCode::Truncated, "runs past the end of the file");
  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset, ~std::uint64_t{0} - 7);
  require_open_error(bytes, ErrorCode::Truncated, "runs past the end of the file");

  bytes = f.bytes();
  patch<std::uint64_t>(bytes, l.footer_offset + 8, 2);  // index ends before the footer
  require_open_error(bytes, ErrorCode::Corrupted, "not at the footer");
}

TEST_CASE("a wrong index checksum is ChecksumMismatch", "[io][container][validation]") {
  const Fixture f;
  const Layout l(f.bytes());
  for (std::size_t at : {l.entry(0), l.entry(1) + 64, l.entry(2) + 87, l.footer_offset + 16}) {
    CAPTURE(at);
    auto bytes = f.bytes();
    bytes[at] ^= 0x40;
    require_open_error(bytes, ErrorCode::ChecksumMismatch, "tile index checksum");
  }
}

TEST_CASE("index entry checks", "[io][container][validation]") {
  const Fixture f;
  const Layout l(f.bytes());
  const auto patched = [&](std::size_t tile, std::size_t field, auto value) {
    auto bytes = f.bytes();
    patch(bytes, l.entry(tile) + field, value);
    fix_index_checksum(bytes);
    return bytes;
  };
  // Version 3 gives the field to the direct point count, at most the
  // tile's points; version 2 reserved it.
  require_open_error(patched(1, 76, std::uint32_t{3}), ErrorCode::Corrupted,
                     "tile 1: 3 direct points, more than its 2 points");
  CHECK_NOTHROW(ContainerReader::from_bytes(patched(1, 76, std::uint32_t{2}), "test.sspc"));
  auto v2 = patched(1, 76, std::uint32_t{1});
  patch<std::uint32_t>(v2, l.entry(0) + 76, std::uint32_t{0});
  fix_index_checksum(v2);
  patch<std::uint32_t>(v2, 8, 2);
  fix_header_checksum(v2);
  require_open_error(v2, ErrorCode::Corrupted, "tile 1: reserved index field");
  require_open_error(patched(2, 8, kNan), ErrorCode::Corrupted, "tile 2: bounding box y");
  require_open_error(patched(0, 24, -0.5), ErrorCode::Corrupted, "tile 0: bounding box is inverted");
  require_open_error(patched(2, 64, (std::uint64_t{1} << 32) + 1), ErrorCode::LimitExceeded,
                     "tile 2: 4294967297 points");
  CHECK(ContainerReader::from_bytes(patched(2, 64, std::uint64_t{1} << 32)).tile(2).point_count ==
        std::uint64_t{1} << 32);
  require_open_error(patched(1, 56, std::uint64_t{7}), ErrorCode::Corrupted,
                     "tile 1: frame size 7");
}

TEST_CASE("frame placement checks", "[io][container][validation]") {
  const Fixture f;
  const Layout l(f.bytes());
  const auto with = [&](std::vector<std::pair<std::size_t, std::uint64_t>> fields) {
    auto bytes = f.bytes();
    for (auto [at, value] : fields) patch<std::uint64_t>(bytes, at, value);
    fix_index_checksum(bytes);
    return bytes;
  };
  const std::size_t off = 48, size = 56;
  SECTION("past the end of the file") {
    require_open_error(with({{l.entry(2) + size, 1000}}), ErrorCode::Truncated,
                       "tile 2: frame at 151 of 1000 bytes runs past the end");
    require_open_error(with({{l.entry(0) + off, ~std::uint64_t{0} - 3}}), ErrorCode::Truncated,
                       "tile 0: frame at");
  }
  SECTION("overlapping the header and blobs") {
    require_open_error(with({{l.entry(0) + off, 132}, {l.entry(0) + size, 11}}),
                       ErrorCode::Corrupted, "tile 0: frame at 132 overlaps the header and blobs");
  }
  SECTION("out of order") {
    auto bytes = f.bytes();
    std::vector<std::uint8_t> first(bytes.begin() + l.entry(0), bytes.begin() + l.entry(1));
    std::copy(bytes.begin() + l.entry(1), bytes.begin() + l.entry(2), bytes.begin() + l.entry(0));
    std::copy(first.begin(), first.end(), bytes.begin() + l.entry(1));
    fix_index_checksum(bytes);
    require_open_error(bytes, ErrorCode::Corrupted, "tile 0: frame at 143 leaves a gap");
  }
  SECTION("overlapping the previous frame") {
    require_open_error(with({{l.entry(1) + off, 142}, {l.entry(1) + size, 9}}),
                       ErrorCode::Corrupted, "tile 1: frame at 142 overlaps tile 0");
  }
  SECTION("a gap between frames") {
    require_open_error(with({{l.entry(0) + size, 9}}), ErrorCode::Corrupted,
                       "tile 1: frame at 143 leaves a gap after 142");
  }
  SECTION("overlapping the index") {
    require_open_error(with({{l.entry(2) + size, 18}}), ErrorCode::Corrupted,
                       "tile 2: frame ends at 169, inside the tile index at 168");
  }
  SECTION("a gap before the index") {
    require_open_error(with({{l.entry(2) + size, 16}}), ErrorCode::Corrupted,
                       "the last frame ends at 167");
  }
}

TEST_CASE("tile reads check the frame", "[io][container][validation]") {
  const Fixture f;
  const Layout l(f.bytes());
  SECTION("a damaged payload fails alone") {
    auto bytes = f.bytes();
    bytes[151 + 8 + 4] ^= 0xFF;
    const ContainerReader r = ContainerReader::from_bytes(bytes, "bad.sspc");
    require_error([&] { r.read_tile_payload(2); }, ErrorCode::ChecksumMismatch,
                  "bad.sspc: byte offset 151: tile 2: frame checksum");
    CHECK(r.read_tile_payload(0) == std::vector<std::uint8_t>{0xAA, 0xBB});
    CHECK(r.read_tile_payload(1).empty());
  }
  SECTION("a wrong frame magic") {
    auto bytes = f.bytes();
    bytes[143] = 'X';
    fix_frame_checksum(bytes, 1);
    const ContainerReader r = ContainerReader::from_bytes(bytes, "bad.sspc");
    require_error([&] { r.read_tile_payload(1); }, ErrorCode::Corrupted,
                  "byte offset 143: tile 1: frame magic");
  }
  SECTION("a wrong tile number") {
    auto bytes = f.bytes();
    patch<std::uint32_t>(bytes, 133 + 4, 2);
    fix_frame_checksum(bytes, 0);
    const ContainerReader r = ContainerReader::from_bytes(bytes, "bad.sspc");
    require_error([&] { r.read_tile_payload(0); }, ErrorCode::Corrupted,
                  "byte offset 137: tile 0: frame carries tile number 2");
  }
}

}  // namespace sspc::io
