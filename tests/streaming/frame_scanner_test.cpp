// io::FrameScanner on containers of opaque payloads: it finds the frames
// the index lists, with the sizes and checksums the index gives them, grows
// the head it gives a payload measure until the measure has enough, checks
// a version 6 attribute section against its XXH64, and stops, saying why,
// at the index, at a cut, or at a frame out of order.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "io/attribute_blob.hpp"
#include "io/byte_order.hpp"
#include "io/container_reader.hpp"
#include "io/container_writer.hpp"
#include "io/frame_scanner.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::io::FrameLayout;
using sspc::io::FrameScanner;
using sspc::io::ScannedFrame;

// Fake payloads: a u32 total length first, and a measure that, to prove
// the scanner gives it more, reads nothing until it has 5000 bytes or the
// whole payload.
std::vector<std::uint8_t> fake_payload(std::uint32_t length, std::uint8_t fill) {
  std::vector<std::uint8_t> p(length, fill);
  sspc::io::store_le<std::uint32_t>(p.data(), length);
  return p;
}

std::uint64_t fake_measure(std::span<const std::uint8_t> head, const std::string& context) {
  if (head.size() < 4) throw sspc::Error(sspc::ErrorCode::Truncated, context + ": head cut");
  const std::uint32_t length = sspc::io::load_le<std::uint32_t>(head.data());
  if (head.size() < std::min<std::uint32_t>(length, 5000))
    throw sspc::Error(sspc::ErrorCode::Truncated, context + ": more head needed");
  return length;
}

struct BuiltContainer {
  sspc::test::ScratchDir dir{"frame-scanner"};
  std::vector<std::uint8_t> bytes;
  std::vector<sspc::io::TileIndexEntry> index;
  std::uint64_t first_frame = 0;

  explicit BuiltContainer(bool attributes) {
    const std::string path = dir.file("built.sspc");
    const std::vector<std::uint8_t> params{1, 2, 3}, dictionary{4, 5}, blob{9, 9, 9, 9};
    {
      sspc::io::ContainerHeader header;
      header.bbox_max = {1, 1, 1};
      sspc::io::ContainerWriter w(path, header, params, dictionary, {},
                                  attributes ? std::span<const std::uint8_t>(blob) : std::span<const std::uint8_t>());
      const std::vector<std::uint32_t> lengths{300, 6000, 90};
      for (std::size_t t = 0; t < lengths.size(); ++t) {
        std::vector<std::uint8_t> section;
        if (attributes)
          section = sspc::io::encode_attribute_section({{0, 0, std::vector<std::uint8_t>(17 * (t + 1), 0x5A)}});
        w.append_tile(fake_payload(lengths[t], static_cast<std::uint8_t>(t + 1)), {0, 0, 0}, {1, 1, 1}, 10, 1, 0,
                      section);
      }
      w.commit();
    }
    bytes = sspc::test::file_bytes(path);
    const auto reader = sspc::io::ContainerReader::from_bytes(bytes);
    for (std::size_t t = 0; t < reader.tile_count(); ++t) index.push_back(reader.tile(t));
    first_frame = reader.frames_offset();
  }

  std::vector<ScannedFrame> scan(std::vector<std::uint8_t> b, FrameLayout layout, std::string* stop = nullptr) const {
    const auto source = sspc::io::memory_source(std::move(b), "built.sspc");
    FrameScanner scanner(*source, first_frame, layout, fake_measure);
    std::vector<ScannedFrame> frames;
    while (auto f = scanner.next()) frames.push_back(std::move(*f));
    CHECK_FALSE(scanner.next());  // stopped for good
    if (stop) *stop = scanner.stop_reason();
    return frames;
  }
};

void check_against_index(const std::vector<ScannedFrame>& frames, const BuiltContainer& c) {
  for (std::size_t t = 0; t < frames.size(); ++t) {
    CHECK(frames[t].tile == t);
    CHECK(frames[t].offset == c.index[t].offset);
    CHECK(frames[t].size == c.index[t].size);
    CHECK(frames[t].checksum == c.index[t].checksum);
  }
}

}  // namespace

TEST_CASE("frame scanner: frames without a size are measured, up to the index", "[io][salvage]") {
  const BuiltContainer c(false);
  std::string stop;
  const auto frames = c.scan(c.bytes, FrameLayout::Plain, &stop);
  REQUIRE(frames.size() == 3);
  check_against_index(frames, c);
  CHECK(frames[1].payload == fake_payload(6000, 2));  // measured from more than the first head
  CHECK(stop.find("tile 3") != std::string::npos);
  CHECK(stop.find("STIL") != std::string::npos);

  // Cut inside tile 1's payload, then inside its frame header.
  for (std::uint64_t length : {c.index[1].offset + 5000, c.index[1].offset + 3}) {
    const auto cut = c.scan({c.bytes.begin(), c.bytes.begin() + static_cast<std::ptrdiff_t>(length)},
                            FrameLayout::Plain, &stop);
    CHECK(cut.size() == 1);
    CHECK(stop.find("tile 1") != std::string::npos);
    CHECK(stop.find("end of the file") != std::string::npos);
  }
}

TEST_CASE("frame scanner: version 6 frames carry their sizes and a checked section", "[io][salvage]") {
  const BuiltContainer c(true);
  std::string stop;
  const auto frames = c.scan(c.bytes, FrameLayout::WithAttributes, &stop);
  REQUIRE(frames.size() == 3);
  check_against_index(frames, c);
  CHECK(frames[2].attribute_section.size() == 2 + 7 + 51);

  std::vector<std::uint8_t> b = c.bytes;
  b[c.index[1].offset + c.index[1].size - 12] ^= 1;  // tile 1's section, before its checksum
  CHECK(c.scan(b, FrameLayout::WithAttributes, &stop).size() == 1);
  CHECK(stop.find("tile 1: attribute section checksum") != std::string::npos);

  // Cut between a payload and its section, and inside the checksum.
  for (std::uint64_t length : {c.index[2].offset + 12 + 90, c.index[2].offset + c.index[2].size - 1}) {
    CHECK(c.scan({c.bytes.begin(), c.bytes.begin() + static_cast<std::ptrdiff_t>(length)},
                 FrameLayout::WithAttributes, &stop)
              .size() == 2);
    CHECK(stop.find("end of the file") != std::string::npos);
  }
}

TEST_CASE("frame scanner: a frame with another tile number stops the scan", "[io][salvage]") {
  const BuiltContainer c(false);
  std::vector<std::uint8_t> b = c.bytes;
  sspc::io::store_le<std::uint32_t>(b.data() + c.index[2].offset + 4, 7);
  std::string stop;
  CHECK(c.scan(b, FrameLayout::Plain, &stop).size() == 2);
  CHECK(stop.find("carries tile number 7") != std::string::npos);
  CHECK(stop.find("byte offset " + std::to_string(c.index[2].offset + 4)) != std::string::npos);
}

TEST_CASE("frame scanner: a resync finds the next frame magic with a number high enough, at any window edge",
          "[streaming][salvage]") {
  // Bytes that are no container: zeros, with frame headers planted where a
  // search window (64 KiB, each overlapping the last by 7 bytes) ends.
  const std::size_t window = std::size_t{1} << 16;
  for (const std::uint64_t planted : {std::uint64_t{window - 8}, std::uint64_t{window - 5}, std::uint64_t{window - 3},
                                      std::uint64_t{window}, std::uint64_t{2 * window - 10}}) {
    INFO("a frame header planted at byte " << planted);
    std::vector<std::uint8_t> b(3 * window, 0);
    const auto plant = [&](std::uint64_t at, std::uint32_t number) {
      std::array<std::uint8_t, sspc::io::kTileFrameHeaderSize> h{};
      sspc::io::encode_tile_frame_header(number, h);
      std::copy(h.begin(), h.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
    };
    plant(100, 2);      // numbered too low: passed over
    plant(planted, 5);
    const auto source = sspc::io::memory_source(b, "zeros.sspc");
    FrameScanner scanner(*source, 0, FrameLayout::Plain, fake_measure);
    CHECK_FALSE(scanner.next());
    REQUIRE(scanner.resync(1, 3));
    CHECK(scanner.position() == planted);
    CHECK(scanner.next_tile() == 5);
    CHECK(scanner.stop_reason().empty());
    CHECK_FALSE(scanner.resync(planted + 1, 3));  // nothing after it
  }
}
