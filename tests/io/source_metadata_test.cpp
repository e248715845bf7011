// SourceMetadata blob: round trip, and a parse that trusts nothing: every
// truncation, bad version, reserved bit, over-long string and trailing byte
// is refused with its code and offset.
#include "io/source_metadata.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::require_error;

SourceMetadata las_metadata() {
  SourceMetadata m;
  m.format = PointFormat::Las;
  LasFrame f;
  f.version_minor = 4;
  f.point_format = 6;
  f.file_source_id = 12;
  f.global_encoding = 0x10;
  f.scale = {0.01, 0.01, 0.001};
  f.offset = {636000, 8480000, -100};
  f.system_identifier = std::string(32, 'S');
  f.generating_software = "lastools";
  f.kept_records = {{"LASF_Projection", 34735, "keys", {1, 2, 3, 4}},
                   {"LASF_Projection", 2112, std::string(32, 'd'), std::vector<std::uint8_t>(300, 7)}};
  m.las = f;
  return m;
}

SourceMetadata parse(const std::vector<std::uint8_t>& bytes) {
  return parse_source_metadata(bytes, "meta");
}

}  // namespace

TEST_CASE("source metadata round trips", "[io][metadata]") {
  for (const SourceMetadata& m : {SourceMetadata{}, SourceMetadata{PointFormat::Xyz, {}, {}, {}}, las_metadata()}) {
    const auto bytes = serialize_source_metadata(m);
    CHECK(parse(bytes) == m);
  }
  CHECK(serialize_source_metadata(SourceMetadata{}) == std::vector<std::uint8_t>{1, 0, 0});
}

// Version 3: what the reader could not keep, listed for `info`.
SourceMetadata with_not_kept(bool sources) {
  SourceMetadata m = las_metadata();
  if (sources) m.sources = {{"a.las", 10}, {"b.las", 0}};
  m.not_kept = {"wave packet descriptors of point format 4 (the waveform data they point to is not kept)",
                std::string(1024, 'x')};
  return m;
}

TEST_CASE("source metadata lists what was not kept, in version 3 only", "[io][metadata]") {
  for (bool sources : {false, true}) {
    const SourceMetadata m = with_not_kept(sources);
    const auto bytes = serialize_source_metadata(m);
    CHECK(bytes[0] == 3);
    CHECK(parse(bytes) == m);
    SourceMetadata plain = m;
    plain.not_kept.clear();
    CHECK(serialize_source_metadata(plain)[0] == (sources ? 2 : 1));  // the lowest version that holds it
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      CAPTURE(sources, n);
      require_error([&] { parse({bytes.begin(), bytes.begin() + static_cast<long>(n)}); }, ErrorCode::Truncated,
                    "meta: byte offset");
    }
  }
  const auto good = serialize_source_metadata(with_not_kept(false));
  const std::size_t list = good.size() - (2 + 87) - (2 + 1024) - 2;  // the count, after a source count of 0
  CHECK(good[list - 4] == 0);
  auto b = good;
  b[list] = 0;
  b[list + 1] = 0;
  require_error([&] { parse(b); }, ErrorCode::Corrupted, "not-kept count of 0");
  b = good;
  b[list + 2] = 0;
  b[list + 3] = 0;
  require_error([&] { parse(b); }, ErrorCode::Corrupted, "not-kept description of 0 bytes");
  SourceMetadata m = with_not_kept(false);
  m.not_kept[1].push_back('y');
  require_error([&] { serialize_source_metadata(m); }, ErrorCode::LimitExceeded, "1025 bytes");
}

TEST_CASE("source metadata parse refuses what it cannot trust", "[io][metadata][errors]") {
  const auto good = serialize_source_metadata(las_metadata());
  SECTION("every truncation") {
    for (std::size_t n = 0; n < good.size(); ++n) {
      CAPTURE(n);
      require_error([&] { parse({good.begin(), good.begin() + static_cast<long>(n)}); },
                    ErrorCode::Truncated, "meta: byte offset");
    }
  }
  SECTION("version") {
    auto b = good;
    b[0] = 4;
    require_error([&] { parse(b); }, ErrorCode::VersionUnsupported, "meta: byte offset 0");
    b[0] = 0;
    require_error([&] { parse(b); }, ErrorCode::VersionUnsupported, "reads 1 to 3");
  }
  SECTION("format, flags, LAS numbers") {
    auto b = good;
    b[1] = 9;
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "unknown point format 9");
    b = good;
    b[2] |= 2;
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "reserved flag bits");
    b = good;
    b[4] = 11;  // point format
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "does not exist");
    b = good;
    for (int i = 0; i < 8; ++i) b[9 + i] = 0;  // x scale 0
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "byte offset 9: scale");
  }
  SECTION("a string longer than its field") {
    auto b = good;
    b[57] = 33;  // system identifier length
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "byte offset 57: system identifier of 33");
  }
  SECTION("a record length past the end") {
    auto b = good;
    b[b.size() - 300 - 4 + 2] = 0xFF;  // third byte of the last record's length
    require_error([&] { parse(b); }, ErrorCode::Truncated, "record data");
  }
  SECTION("trailing bytes") {
    auto b = good;
    b.push_back(0);
    require_error([&] { parse(b); }, ErrorCode::Corrupted, "1 bytes after the metadata");
  }
  SECTION("over the size limit") {
    std::vector<std::uint8_t> big(kMaxSourceMetadataBytes + 1, 0);
    require_error([&] { parse(big); }, ErrorCode::LimitExceeded, "over the limit");
    SourceMetadata m = las_metadata();
    m.las->kept_records[1].data.assign(kMaxSourceMetadataBytes, 0);
    require_error([&] { serialize_source_metadata(m); }, ErrorCode::LimitExceeded, "limit");
  }
}

}  // namespace sspc::io
