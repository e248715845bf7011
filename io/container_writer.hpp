#pragma once
// Streams a .sspc container: the header and the blobs at construction (or
// once they are known, the file opened before), each tile frame as it is
// appended, the tile index and the footer at
// commit(). The file is written under a temporary name and renamed onto
// `path` by commit(); without it nothing is left behind.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/container_format.hpp"

namespace sspc::io {

// The bytes of a container, part by part, for writers that place the parts
// themselves (several processes writing one file at offsets); the
// ContainerWriter below streams the same bytes. `name` goes in messages.

// The file header and the blobs. Throws as the ContainerWriter constructor.
std::vector<std::uint8_t> encode_container_head(const std::string& name, const ContainerHeader& header,
                                                std::span<const std::uint8_t> parameters,
                                                std::span<const std::uint8_t> dictionary,
                                                std::span<const std::uint8_t> metadata,
                                                std::span<const std::uint8_t> attributes);

// What one tile is in the container: its index entry (offset set to
// `offset`) and the frame bytes appended to `frame`. with_attributes: a
// version 6 file. Throws as ContainerWriter::append_tile.
struct TileFrameInput {
  std::uint32_t number = 0;
  std::span<const std::uint8_t> payload;
  std::array<double, 3> bbox_min{};
  std::array<double, 3> bbox_max{};
  std::uint64_t point_count = 0;
  std::uint32_t seed_count = 0;
  std::uint32_t direct_count = 0;
  std::span<const std::uint8_t> attribute_section;
};
TileIndexEntry encode_tile_frame(const std::string& name, const TileFrameInput& tile, bool with_attributes,
                                 std::uint64_t offset, std::vector<std::uint8_t>& frame);

// The tile index and the footer for frames ending at `index_offset`.
std::vector<std::uint8_t> encode_container_tail(std::span<const TileIndexEntry> index, std::uint64_t index_offset);

class ContainerWriter {
 public:
  // Throws InvalidArgument for a header the reader would reject (scale not
  // finite and > 0, a bounding box not finite or inverted), LimitExceeded
  // for blobs over their limits, Io when the file cannot be written.
  // metadata: what the input's format needs to be written back in its own
  // frame (io/source_metadata.hpp); may be empty.
  // attributes: the attribute blob (what each attribute is and how it is
  // coded); non-empty makes a version 6 file, whose tiles carry attribute
  // sections.
  ContainerWriter(std::string path, const ContainerHeader& header,
                  std::span<const std::uint8_t> parameters,
                  std::span<const std::uint8_t> dictionary,
                  std::span<const std::uint8_t> metadata = {},
                  std::span<const std::uint8_t> attributes = {});
  // Opens the file (throwing as above when it cannot be written) without
  // its head, for a writer whose blobs wait on the first tile; write_head
  // must come before append_tile and commit (Internal otherwise).
  explicit ContainerWriter(std::string path);
  void write_head(const ContainerHeader& header, std::span<const std::uint8_t> parameters,
                  std::span<const std::uint8_t> dictionary, std::span<const std::uint8_t> metadata = {},
                  std::span<const std::uint8_t> attributes = {});
  bool has_head() const { return has_head_; }
  ~ContainerWriter();
  ContainerWriter(const ContainerWriter&) = delete;
  ContainerWriter& operator=(const ContainerWriter&) = delete;

  // Writes one tile frame and returns its tile number (0, 1, ...). Throws
  // InvalidArgument for a bad box, LimitExceeded past kMaxTilePointCount
  // points or kMaxTileCount tiles, Io.
  // attribute_section: the tile's attribute streams as the codec frames
  // them, to which the writer appends their XXH64; only in a version 6
  // file (InvalidArgument otherwise).
  std::uint32_t append_tile(std::span<const std::uint8_t> payload,
                            const std::array<double, 3>& bbox_min,
                            const std::array<double, 3>& bbox_max,
                            std::uint64_t point_count,
                            std::uint32_t seed_count,
                            std::uint32_t direct_count = 0,
                            std::span<const std::uint8_t> attribute_section = {});
  // Writes the index and the footer, flushes and renames. Throws Io.
  void commit();

  std::uint64_t bytes_written() const { return file_.bytes_written(); }
  std::size_t tile_count() const { return index_.size(); }
  const std::string& path() const { return file_.target(); }

 private:
  AtomicFile file_;
  std::vector<TileIndexEntry> index_;
  bool attributes_ = false;  // version 6
  bool has_head_ = false;

  void require_head(const char* what) const;
};

}  // namespace sspc::io
