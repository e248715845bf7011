#pragma once
// Bucket files: two per tile, one for the points the tile owns and one for
// its halo points, each a headerless run of little-endian records
//   f32 dx, f32 dy, f32 dz      the point minus the tile's base point
//                               (f64 x, y, z themselves with exact_coordinates)
//   [f32 nx, f32 ny, f32 nz]    only when the input has normals
//   [attribute values]          the input's attributes in their own types,
//                               field after field (AttributeTable rows)
// in the order the points were read from the input. Offsets from a base
// inside the tile keep float precision at the scale of a tile while the
// file costs what a float PLY of the same points costs.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "io/point_block.hpp"

namespace sspc::streaming {

enum class BucketKind : std::uint8_t { Own = 0, Halo = 1 };

// What each record of a bucket holds besides the coordinates.
struct BucketLayout {
  bool normals = false;
  std::vector<io::AttributeField> attributes;
  // The coordinates as read, in doubles: kept points promise every point
  // within M of itself, which float offsets over a wide tile would not keep.
  bool exact_coordinates = false;
  std::size_t record_size() const;
};

// "<directory>/tile-<index>-own.bin" or "<directory>/tile-<index>-halo.bin"
std::string bucket_path(const std::string& directory, std::size_t tile, BucketKind kind);

// When several processes bucket the input together, each its share of it
// (streaming/bucketing_group.hpp), each writes its own part of a bucket:
// "<directory>/tile-<index>-own.<part>.bin" and so on. The parts in part
// order are the bucket, since the shares in part order are the input.
std::string bucket_part_path(const std::string& directory, std::size_t tile, BucketKind kind, int part);

// Appends records to many bucket files through per-bucket buffers. Memory is
// bounded by `buffer_budget` bytes in total (each bucket gets an equal share,
// capped at kMaxBucketBuffer, at least one record) and by kMaxOpenFiles open
// handles: a full buffer is appended to its file, and the oldest open
// handle is closed when another one is needed.
class BucketWriterSet {
 public:
  static constexpr std::size_t kMaxBucketBuffer = 64 * 1024;
  static constexpr std::size_t kMaxOpenFiles = 64;

  // One base point per tile: records hold the point minus its tile's base.
  // part >= 0: the set writes that part of every bucket (bucket_part_path).
  BucketWriterSet(std::string directory, std::vector<std::array<double, 3>> bases, BucketLayout layout,
                  std::size_t buffer_budget, int part = -1);
  ~BucketWriterSet();  // closes handles without flushing: finish() did or failed
  BucketWriterSet(const BucketWriterSet&) = delete;
  BucketWriterSet& operator=(const BucketWriterSet&) = delete;

  // Point i of `block`, whose layout must be the set's. Throws Io.
  void append(std::size_t tile, BucketKind kind, const io::PointBlock& block, std::size_t i);
  // Writes every buffer out and closes every file. Throws Io.
  void finish();

  std::size_t bucket_buffer_bytes() const { return capacity_; }

 private:
  static std::size_t slot(std::size_t tile, BucketKind kind) {
    return 2 * tile + static_cast<std::size_t>(kind);
  }
  std::string path(std::size_t slot) const;
  void flush(std::size_t slot);
  std::FILE* handle(std::size_t slot);
  void close(std::size_t slot);

  std::string directory_;
  int part_ = -1;
  std::vector<std::array<double, 3>> bases_;
  BucketLayout layout_;
  std::size_t record_size_;
  std::size_t capacity_;
  std::vector<std::vector<std::uint8_t>> buffers_;  // per slot
  std::vector<std::FILE*> files_;                   // per slot
  std::vector<std::size_t> open_ring_;  // slots with an open handle
  std::size_t ring_next_ = 0;           // ring position to recycle next when full
};

// Appends the `records` points of one bucket file to `out`: base + offset in
// double, the normals when the layout has them (then `out` must hold
// normals for every point it already has, and none otherwise) and the
// attributes (`out` must have the layout's fields). A missing file is an
// empty bucket. Throws InvalidArgument for such a layout mismatch, Io when
// the file cannot be read, Corrupted naming the file when its size disagrees
// with `records`, Truncated when it ends early while being read.
void read_bucket(const std::string& path, const std::array<double, 3>& base, const BucketLayout& layout,
                 std::uint64_t records, io::PointBlock& out);

// read_bucket of tile `tile`'s bucket of `kind`: the one file when `parts`
// is 0, else parts 0 to parts - 1 in order (each as long as its file; a
// missing one is empty), which must hold `records` together (Corrupted
// naming the directory and tile otherwise).
void read_bucket_parts(const std::string& directory, std::size_t tile, BucketKind kind, int parts,
                       const std::array<double, 3>& base, const BucketLayout& layout, std::uint64_t records,
                       io::PointBlock& out);

// A tile's points as its buckets in `directory` hold them (read_bucket_parts
// with `parts`), own then halo, with `base` the tile's base point.
// Attribute columns whose values all repeat are folded
// (AttributeTable::fold_repeats): the tiles in flight set a compression's
// peak memory. Throws as read_bucket_parts.
io::PointBlock read_tile_buckets(const std::string& directory, std::size_t tile, int parts,
                                 const std::array<double, 3>& base, const BucketLayout& layout, std::uint64_t own,
                                 std::uint64_t halo);

}  // namespace sspc::streaming
