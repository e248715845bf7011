#pragma once
// Builds small containers for the container tests and patches their bytes
// while keeping the other checks satisfied.
#include <string>
#include <vector>

#include "io/byte_order.hpp"
#include "io/checksum.hpp"
#include "io/container_format.hpp"
#include "io/container_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io::test {

struct TileSpec {
  std::vector<std::uint8_t> payload;
  std::array<double, 3> bbox_min{};
  std::array<double, 3> bbox_max{};
  std::uint64_t point_count = 0;
  std::uint32_t seed_count = 0;
  std::uint32_t direct_count = 0;
};

inline ContainerHeader sample_header() {
  ContainerHeader h;
  h.origin = {1.5, -2, 0.25};
  h.scale = 0.001;
  h.bbox_min = {-1, -2, -3};
  h.bbox_max = {4, 5, 6};
  h.input_point_count = 7;
  return h;
}

inline std::vector<TileSpec> sample_tiles() {
  return {{{0xAA, 0xBB}, {0, 0, 0}, {1, 1, 1}, 5, 2, 3},
          {{}, {1, 1, 1}, {1, 1, 1}, 2, 1},
          {{1, 2, 3, 4, 5, 6, 7, 8, 9}, {-1, -2, -3}, {0, 0, 0}, 1000, 30}};
}

inline std::vector<std::uint8_t> build_container(
    const TempDir& dir, const ContainerHeader& header,
    const std::vector<std::uint8_t>& parameters, const std::vector<std::uint8_t>& dictionary,
    const std::vector<TileSpec>& tiles, const std::vector<std::uint8_t>& metadata = {}) {
  const std::string path = dir.file("built.sspc");
  {
    ContainerWriter writer(path, header, parameters, dictionary, metadata);
    for (const TileSpec& t : tiles) {
      writer.append_tile(t.payload, t.bbox_min, t.bbox_max, t.point_count, t.seed_count, t.direct_count);
    }
    writer.commit();
  }
  return read_bytes(path);
}

template <class T>
void patch(std::vector<std::uint8_t>& bytes, std::size_t offset, T value) {
  store_le<T>(bytes.data() + offset, value);
}

template <class T>
T peek(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  return load_le<T>(bytes.data() + offset);
}

// Offsets inside a container with the given blob sizes.
struct Layout {
  std::uint64_t data_offset;   // first frame
  std::uint64_t index_offset;  // from the footer
  std::uint64_t tile_count;
  std::uint64_t footer_offset;

  explicit Layout(const std::vector<std::uint8_t>& bytes)
      : data_offset(kFileHeaderSize + peek<std::uint32_t>(bytes, 104) +
                    peek<std::uint32_t>(bytes, 108) + peek<std::uint32_t>(bytes, 112)),
        index_offset(peek<std::uint64_t>(bytes, bytes.size() - kFooterSize)),
        tile_count(peek<std::uint64_t>(bytes, bytes.size() - kFooterSize + 8)),
        footer_offset(bytes.size() - kFooterSize) {}
  std::size_t entry(std::size_t i) const { return index_offset + i * kTileIndexEntrySize; }
};

// Rewrites the header checksum to match the (patched) header and blobs.
inline void fix_header_checksum(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t p = peek<std::uint32_t>(bytes, 104);
  const std::uint32_t d = peek<std::uint32_t>(bytes, 108);
  const std::uint32_t m = peek<std::uint32_t>(bytes, 112);
  Xxh64 hash;
  hash.update(std::span(bytes).first(kHeaderChecksumOffset));
  hash.update(std::span(bytes).subspan(kFileHeaderSize, std::size_t{p} + d + m));
  patch<std::uint64_t>(bytes, kHeaderChecksumOffset, hash.digest());
}

// Rewrites the index checksum in the footer to match the (patched) index.
inline void fix_index_checksum(std::vector<std::uint8_t>& bytes) {
  const Layout l(bytes);
  patch<std::uint64_t>(bytes, l.footer_offset + 16,
                       xxh64(std::span(bytes).subspan(l.index_offset,
                                                      l.tile_count * kTileIndexEntrySize)));
}

// Rewrites tile i's frame checksum in the index, then the index checksum.
inline void fix_frame_checksum(std::vector<std::uint8_t>& bytes, std::size_t i) {
  const Layout l(bytes);
  const auto offset = peek<std::uint64_t>(bytes, l.entry(i) + 48);
  const auto size = peek<std::uint64_t>(bytes, l.entry(i) + 56);
  patch<std::uint64_t>(bytes, l.entry(i) + 80, xxh64(std::span(bytes).subspan(offset, size)));
  fix_index_checksum(bytes);
}

}  // namespace sspc::io::test
