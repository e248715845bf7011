#pragma once
// Bucket files: one per tile, a headerless run of little-endian records
//   f64 x, f64 y, f64 z, u8 flag (kOwnPoint or kHaloPoint)
//   [f32 nx, f32 ny, f32 nz]   only when the input has normals
// in the order the points were read from the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "io/point_block.hpp"

namespace sspc::streaming {

inline constexpr std::uint8_t kOwnPoint = 0;
inline constexpr std::uint8_t kHaloPoint = 1;

constexpr std::size_t bucket_record_size(bool normals) {
  return 3 * 8 + 1 + (normals ? 3 * 4 : 0);
}

// "<directory>/tile-<index>.bin"
std::string bucket_path(const std::string& directory, std::size_t tile);

// Appends records to many bucket files through per-tile buffers. Memory is
// bounded by `buffer_budget` bytes in total (each tile gets an equal share,
// capped at kMaxTileBuffer, at least one record) and by kMaxOpenFiles open
// handles: a full buffer is appended to its file, and the oldest open
// handle is closed when another one is needed.
class BucketWriterSet {
 public:
  static constexpr std::size_t kMaxTileBuffer = 64 * 1024;
  static constexpr std::size_t kMaxOpenFiles = 64;

  BucketWriterSet(std::string directory, std::size_t tiles, bool normals,
                  std::size_t buffer_budget);
  ~BucketWriterSet();  // closes handles without flushing: finish() did or failed
  BucketWriterSet(const BucketWriterSet&) = delete;
  BucketWriterSet& operator=(const BucketWriterSet&) = delete;

  // `normal` is read only when the set was made with normals. Throws Io.
  void append(std::size_t tile, const double* xyz, const float* normal, std::uint8_t flag);
  // Writes every buffer out and closes every file. Throws Io.
  void finish();

  std::size_t tile_buffer_bytes() const { return capacity_; }

 private:
  void flush(std::size_t tile);
  std::FILE* handle(std::size_t tile);
  void close(std::size_t tile);

  std::string directory_;
  bool normals_;
  std::size_t record_size_;
  std::size_t capacity_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<std::FILE*> files_;
  std::vector<std::size_t> open_ring_;  // tiles with an open handle
  std::size_t ring_next_ = 0;           // slot to recycle next when full
};

// Reads one bucket file holding exactly `records` records into `out` (xyz,
// and normals when `normals`) and `flags`. A missing file stands for an
// empty bucket. Throws Io when the file cannot be read, Corrupted naming the
// file when its size or a flag byte disagrees with what was written.
void read_bucket(const std::string& path, bool normals, std::uint64_t records,
                 io::PointBlock& out, std::vector<std::uint8_t>& flags);

}  // namespace sspc::streaming
