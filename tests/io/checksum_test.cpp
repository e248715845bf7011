// XXH64 against published vectors, and the incremental form against the
// one-shot form over many ways of splitting the input.
#include "io/checksum.hpp"
#include "io_test_support.hpp"

namespace sspc::io {

TEST_CASE("xxh64 matches the reference vectors (seed 0)", "[io][checksum]") {
  const auto text = [](std::string_view s) {
    return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()),
                                         s.size());
  };
  CHECK(xxh64({}) == 0xEF46DB3751D8E999ull);
  CHECK(xxh64(text("a")) == 0xD24EC4F1A98C6E5Bull);
  CHECK(xxh64(text("abc")) == 0x44BC2CF5AD770999ull);
  // 0, 1, ..., 99: past the 32-byte stripes; value from an independent
  // implementation of the published algorithm.
  std::vector<std::uint8_t> ramp(100);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i);
  CHECK(xxh64(ramp) == 0x6AC1E58032166597ull);
}

TEST_CASE("incremental xxh64 equals one-shot xxh64 for any split", "[io][checksum]") {
  test::Rng rng(3);
  std::vector<std::uint8_t> data(1000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng.next());
  const std::uint64_t expected = xxh64(data);
  for (int trial = 0; trial < 50; ++trial) {
    Xxh64 hash;
    std::size_t at = 0;
    while (at < data.size()) {
      const std::size_t n = std::min<std::size_t>(rng.next() % 70, data.size() - at);
      hash.update(std::span(data).subspan(at, n));
      at += n;
    }
    CHECK(hash.digest() == expected);
  }
  Xxh64 moved_from;
  moved_from.update(std::span(data).first(10));
  Xxh64 moved = std::move(moved_from);
  moved.update(std::span(data).subspan(10));
  CHECK(moved.digest() == expected);
  CHECK(moved.digest() == expected);  // digest does not consume the state
}

}  // namespace sspc::io
