#include "io/laz/laz_record_writer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_chunk_table.hpp"
#include "io/laz/laz_pointwise_chunk.hpp"

#include "io/laz/laz_layered_chunk.hpp"

namespace sspc::io::laz {
namespace {

constexpr std::size_t kChunksPerThread = 2;

std::size_t batch_chunks() {
  return static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency())) * kChunksPerThread;
}

}  // namespace

LazRecordWriter::LazRecordWriter(std::uint8_t point_format, std::uint16_t record_length, Sink sink,
                                 std::uint64_t point_data_offset, std::uint32_t chunk_size)
    : vlr_(default_laz_vlr(point_format, record_length, chunk_size)),
      record_length_(record_length),
      sink_(std::move(sink)),
      point_data_offset_(point_data_offset),
      chunk_size_(chunk_size) {
  if (chunk_size == 0 || chunk_size == kVariableChunkSize) {
    throw Error(ErrorCode::InvalidArgument, "laz: chunk size " + std::to_string(chunk_size));
  }
  if (point_format == 4 || point_format == 5) {
    throw Error(ErrorCode::VersionUnsupported,
                "laz: writing point format " + std::to_string(point_format) + " (wave packets) is not supported");
  }
  // Until patched, the offset reads as "no chunk table yet" (the point
  // data start itself), the convention for an interrupted writer.
  std::array<std::uint8_t, 8> placeholder{};
  store_le<std::int64_t>(placeholder.data(), static_cast<std::int64_t>(point_data_offset_));
  sink_(placeholder);
  written_ = placeholder.size();
}

std::vector<std::uint8_t> LazRecordWriter::encode_chunk(std::span<const std::uint8_t> records,
                                                        std::size_t points) const {
  if (vlr_.compressor == LazCompressor::LayeredChunked) {
    return encode_layered_chunk(vlr_.items, records, points);
  }
  return encode_pointwise_chunk(vlr_.items, records, points);
}

void LazRecordWriter::flush_chunks(std::size_t chunks) {
  const std::size_t pending_points = pending_.size() / record_length_;
  const std::size_t n = std::min(chunks, (pending_points + chunk_size_ - 1) / chunk_size_);
  if (n == 0) return;
  std::vector<std::vector<std::uint8_t>> coded(n);
  const std::size_t chunk_bytes = std::size_t{chunk_size_} * record_length_;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::size_t first = k * chunk_size_;
      const std::size_t points = std::min<std::size_t>(chunk_size_, pending_points - first);
      coded[k] = encode_chunk(std::span<const std::uint8_t>(pending_).subspan(k * chunk_bytes, points * record_length_),
                              points);
    }
  });
  std::size_t used_points = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t points = std::min<std::size_t>(chunk_size_, pending_points - k * chunk_size_);
    if (coded[k].size() > 0xFFFFFFFFu) {
      throw Error(ErrorCode::LimitExceeded, "laz: chunk of " + std::to_string(coded[k].size()) + " bytes");
    }
    sink_(coded[k]);
    written_ += coded[k].size();
    sizes_.push_back(coded[k].size());
    counts_.push_back(points);
    used_points += points;
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(used_points * record_length_));
}

void LazRecordWriter::write(std::span<const std::uint8_t> records, std::size_t point_count) {
  if (finished_) throw Error(ErrorCode::Internal, "laz: write after finish");
  if (records.size() / record_length_ < point_count) {
    throw Error(ErrorCode::InvalidArgument, "laz: " + std::to_string(point_count) + " records in " +
                                                std::to_string(records.size()) + " bytes");
  }
  const std::size_t bytes = point_count * record_length_;
  pending_.insert(pending_.end(), records.begin(), records.begin() + static_cast<std::ptrdiff_t>(bytes));
  points_ += point_count;
  const std::size_t batch = batch_chunks();
  while (pending_.size() / record_length_ >= batch * chunk_size_) flush_chunks(batch);
}

LazWriteResult LazRecordWriter::finish() {
  if (finished_) throw Error(ErrorCode::Internal, "laz: finish twice");
  finished_ = true;
  while (!pending_.empty()) flush_chunks(batch_chunks());
  LazWriteResult result;
  result.vlr = vlr_;
  result.chunk_table_offset = point_data_offset_ + written_;
  const auto table = encode_laz_chunk_table(sizes_, counts_, false);
  sink_(table);
  written_ += table.size();
  result.bytes_written = written_;
  result.point_count = points_;
  return result;
}

}  // namespace sspc::io::laz
