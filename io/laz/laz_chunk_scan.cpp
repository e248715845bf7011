#include "io/laz/laz_chunk_scan.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/laz/laz_layered_chunk.hpp"
#include "io/laz/laz_pointwise_chunk.hpp"
#include "io/laz/laz_vlr.hpp"

namespace sspc::io::laz {
namespace {

// Bytes a pointwise chunk's decoder gets at first: its raw size and some,
// which a compressed chunk fits in; one that does not gets all the rest of
// the point data (so the scan stays linear in the file size).
constexpr std::uint64_t kWindowSlack = 1024;
// The records of one chunk are decoded into memory: a chunk size past this
// is refused rather than allocated.
constexpr std::uint64_t kMaxChunkRecordBytes = 1ull << 30;

class ChunkScanner {
 public:
  ChunkScanner(const ByteSource& source, const LazVlr& vlr, std::uint64_t end)
      : source_(source), vlr_(vlr), end_(end), record_length_(laz_record_length(vlr.items)) {
    if (vlr.compressor == LazCompressor::PointwiseChunked) pointwise_.emplace(vlr.items);
  }

  // The bytes of the chunk of `points` points at `where.offset`.
  std::uint64_t extent(std::uint64_t points, const ChunkContext& where) {
    const std::uint64_t remaining = end_ > where.offset ? end_ - where.offset : 0;
    if (pointwise_) return pointwise_extent(points, remaining, where);
    read(where, std::min<std::uint64_t>(remaining, record_length_ + 4 + 4 * (16 + record_length_)));
    const std::uint64_t n = layered_chunk_extent(vlr_.items, bytes_, static_cast<std::size_t>(points), where);
    if (n > remaining) {
      throw Error(ErrorCode::Truncated, where.describe() + ": the chunk's " + std::to_string(n) +
                                            " bytes run past the point data's end at byte offset " +
                                            std::to_string(end_));
    }
    return n;
  }

 private:
  std::uint64_t pointwise_extent(std::uint64_t points, std::uint64_t remaining, const ChunkContext& where) {
    if (points * record_length_ > kMaxChunkRecordBytes) {
      throw Error(ErrorCode::LimitExceeded, where.describe() + ": " + std::to_string(points) +
                                                " points of " + std::to_string(record_length_) +
                                                " bytes in one chunk");
    }
    records_.resize(static_cast<std::size_t>(points * record_length_));
    std::uint64_t window = std::min(remaining, points * record_length_ + kWindowSlack);
    for (;;) {
      read(where, window);
      try {
        return pointwise_->decode(bytes_, static_cast<std::size_t>(points), records_, where, ChunkEnd::Open);
      } catch (const Error&) {
        if (window == remaining) throw;
        window = remaining;  // a chunk larger than its raw records
      }
    }
  }

  void read(const ChunkContext& where, std::uint64_t n) {
    bytes_.resize(static_cast<std::size_t>(n));
    if (source_.read_at(where.offset, bytes_) != bytes_.size()) {
      throw Error(ErrorCode::Truncated, where.describe() + ": short read of " + std::to_string(n) + " bytes");
    }
  }

  const ByteSource& source_;
  const LazVlr& vlr_;
  std::uint64_t end_;
  std::uint64_t record_length_;
  std::optional<PointwiseChunkDecoder> pointwise_;
  std::vector<std::uint8_t> bytes_, records_;
};

}  // namespace

LazChunkTable scan_laz_chunks(const ByteSource& source, const LazVlr& vlr, std::uint64_t chunks_start,
                              std::uint64_t point_count, std::uint64_t data_end,
                              std::optional<std::uint64_t> table_offset) {
  const std::string& name = source.name();
  const std::uint32_t chunk_size = vlr.chunk_size;
  if (chunk_size == 0 || chunk_size == kVariableChunkSize) {
    throw Error(ErrorCode::Internal, name + ": LAZ chunks of chunk size " + std::to_string(chunk_size) +
                                         " cannot be found without their table");
  }
  // The chunks are looked for up to the end of the point data: a table
  // offset that failed may be garbage (a writer's -1 makes the reader take
  // the file's last 8 bytes for it).
  const std::uint64_t end = std::min(data_end, source.size());
  const std::uint64_t record_length = laz_record_length(vlr.items);
  const std::uint64_t count = point_count / chunk_size + (point_count % chunk_size != 0 ? 1 : 0);
  // Each chunk starts with a raw record: bound the count before anything
  // is allocated for it.
  const std::uint64_t available = end > chunks_start ? end - chunks_start : 0;
  if (record_length == 0 || count > available / record_length) {
    throw Error(ErrorCode::Corrupted, name + ": " + std::to_string(point_count) + " points in LAZ chunks of " +
                                          std::to_string(chunk_size) + " need " + std::to_string(count) +
                                          " chunks, more than the point data's " + std::to_string(available) +
                                          " bytes hold");
  }
  ChunkScanner scanner(source, vlr, end);
  LazChunkTable t;
  std::uint64_t offset = chunks_start, first = 0;
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::uint64_t points = std::min<std::uint64_t>(chunk_size, point_count - first);
    const ChunkContext where{name, static_cast<std::size_t>(k), offset};
    const std::uint64_t n = scanner.extent(points, where);
    t.offsets.push_back(offset);
    t.sizes.push_back(n);
    t.point_counts.push_back(points);
    t.first_points.push_back(first);
    offset += n;
    first += points;
  }
  if (table_offset && offset != *table_offset) {
    const ChunkContext last{name, t.size() == 0 ? 0 : t.size() - 1, t.size() == 0 ? chunks_start : t.offsets.back()};
    throw Error(ErrorCode::Corrupted, last.describe() + ": the header's " + std::to_string(point_count) +
                                          " points end at byte offset " + std::to_string(offset) +
                                          ", the chunk table starts at " + std::to_string(*table_offset) +
                                          ": the point count disagrees with the chunks");
  }
  t.table_offset = offset;
  return t;
}

}  // namespace sspc::io::laz
