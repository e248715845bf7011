#include "io/laz/laz_record_reader.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <string>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_chunk_scan.hpp"
#include "io/laz/laz_pointwise_chunk.hpp"
#include "io/laz/laz_vlr.hpp"

#include "io/laz/laz_layered_chunk.hpp"

namespace sspc::io::laz {

struct LazRecordReader::Layout {
  std::shared_ptr<const ByteSource> source;
  std::uint64_t point_count = 0;
  std::uint16_t record_length = 0;
  std::uint8_t point_format = 0;
  LazVlr vlr;
  LazChunkTable table;
  std::vector<std::string> notes;  // the chunk table rebuilt, and why
  // Pointwise item codecs, one set per thread, made on its first chunk
  // and reset at every chunk after (their models are built once).
  mutable tbb::enumerable_thread_specific<std::unique_ptr<PointwiseChunkDecoder>> pointwise;

  void decode(std::size_t i, std::vector<std::uint8_t>& records) const;
};

struct LazRecordReader::Prefetch {
  tbb::task_group group;
  std::vector<std::vector<std::uint8_t>> chunks;
  std::size_t first = 0;
  bool running = false;

  // Waits for the batch in flight; its error, if any, is the caller's.
  void finish() {
    if (!running) return;
    running = false;
    group.wait();
  }
};

namespace {

// Chunks decoded per batch and worker thread: enough to keep every thread
// busy through uneven chunks, few enough to bound memory (two batches are
// alive at a time: the one handed out and the one decoding).
constexpr std::size_t kChunksPerThread = 2;
constexpr std::uint64_t kReusedChunkBytes = 16u << 20;

std::size_t batch_chunks() {
  return static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency())) * kChunksPerThread;
}

// Decodes the chunks at positions first.. of `selection` (of the file when
// null) into `chunks`.
void decode_range(const LazRecordReader::Layout& layout, const std::vector<std::size_t>* selection,
                  std::size_t first, std::vector<std::vector<std::uint8_t>>& chunks) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k)
                        layout.decode(selection ? (*selection)[first + k] : first + k, chunks[k]);
                    });
}

}  // namespace

void LazRecordReader::Layout::decode(std::size_t i, std::vector<std::uint8_t>& records) const {
  if (i >= table.size()) {
    throw Error(ErrorCode::InvalidArgument, source->name() + ": no LAZ chunk " + std::to_string(i) + " (" +
                                                std::to_string(table.size()) + " chunks)");
  }
  const ChunkContext where{source->name(), i, table.offsets[i]};
  const std::uint64_t points = table.point_counts[i];
  // The count was checked against the header; the product against memory.
  if (points > std::numeric_limits<std::size_t>::max() / record_length) {
    throw Error(ErrorCode::LimitExceeded, where.describe() + ": " + std::to_string(points) + " points");
  }
  records.resize(static_cast<std::size_t>(points) * record_length);
  // One buffer per thread for the coded bytes: chunks are decoded one
  // after another on each thread, and a fresh buffer each time costs page
  // faults comparable to the decoding itself. Only ordinary chunk sizes
  // are kept past the call.
  thread_local std::vector<std::uint8_t> reused;
  std::vector<std::uint8_t> once;
  auto& bytes = table.sizes[i] <= kReusedChunkBytes ? reused : once;
  bytes.resize(static_cast<std::size_t>(table.sizes[i]));
  if (source->read_at(table.offsets[i], bytes) != bytes.size()) {
    throw Error(ErrorCode::Truncated, where.describe() + ": the file ends inside the chunk's " +
                                          std::to_string(bytes.size()) + " bytes");
  }
  if (vlr.compressor == LazCompressor::LayeredChunked) {
    decode_layered_chunk(vlr.items, bytes, static_cast<std::size_t>(points), records, where);
    return;
  }
  std::unique_ptr<PointwiseChunkDecoder>& decoder = pointwise.local();
  if (!decoder) {
    try {
      decoder = std::make_unique<PointwiseChunkDecoder>(vlr.items);
    } catch (const Error& e) {
      throw Error(e.code(), where.describe() + ": " + e.what());
    }
  }
  decoder->decode(bytes, static_cast<std::size_t>(points), records, where,
                  vlr.compressor == LazCompressor::Pointwise ? ChunkEnd::Open : ChunkEnd::Exact);
}

namespace {

// Where a chunk table stands whose offset is usable and whose version
// field is the format's 0, though the table failed a check; else none.
std::optional<std::uint64_t> standing_table(const ByteSource& source, std::uint64_t point_data_offset,
                                            std::uint64_t end) {
  std::uint64_t at = 0;
  try {
    at = locate_laz_chunk_table(source, point_data_offset, end);
  } catch (const Error&) {
    return std::nullopt;  // no usable offset: the chunks run to the end of the point data
  }
  std::array<std::uint8_t, 4> version{};
  if (source.read_at(at, version) != version.size() || load_le<std::uint32_t>(version.data()) != 0) {
    return std::nullopt;
  }
  return at;
}

// The chunk table as the file has it or, when that is missing or does not
// pass its checks and the chunks are of a fixed size, as reading the
// chunks in sequence finds it (with a note saying so).
LazChunkTable chunk_table_of(const ByteSource& source, const LazVlr& vlr, std::uint64_t point_data_offset,
                             std::uint64_t point_count, std::uint64_t end, std::vector<std::string>& notes) {
  try {
    return read_laz_chunk_table(source, point_data_offset, point_count, vlr.chunk_size, end);
  } catch (const Error& e) {
    if (vlr.chunk_size == kVariableChunkSize) {
      throw Error(e.code(), std::string(e.what()) +
                                "; the chunks vary in size, so without the table they cannot be found");
    }
    const std::optional<std::uint64_t> table_at = standing_table(source, point_data_offset, end);
    LazChunkTable table;
    try {
      table = scan_laz_chunks(source, vlr, point_data_offset + 8, point_count, end, table_at);
    } catch (const Error& scan) {
      throw Error(scan.code(), std::string(scan.what()) + " (reading the chunks in sequence, since " +
                                   e.what() + ")");
    }
    notes.push_back(std::string(e.what()) + ": the table was rebuilt by reading the " +
                    std::to_string(table.size()) + " chunks in sequence");
    return table;
  }
}

}  // namespace

LazRecordReader::LazRecordReader(std::shared_ptr<const ByteSource> source,
                                 std::uint64_t point_data_offset, std::uint64_t point_count,
                                 std::uint16_t record_length, std::uint8_t point_format, LazVlr vlr,
                                 std::uint64_t data_end)
    : ahead_(std::make_unique<Prefetch>()) {
  auto layout = std::make_shared<Layout>();
  layout->source = std::move(source);
  layout->point_count = point_count;
  layout->record_length = record_length;
  layout->point_format = point_format;
  layout->vlr = std::move(vlr);
  const std::string& name = layout->source->name();
  const std::size_t covered = laz_record_length(layout->vlr.items);
  if (covered != record_length || record_length == 0) {
    throw Error(ErrorCode::Corrupted, name + ": LAZ items cover " + std::to_string(covered) + " bytes of a " +
                                          std::to_string(record_length) + "-byte record");
  }
  const std::uint64_t end = std::min(data_end, layout->source->size());
  if (point_data_offset > end) {
    throw Error(ErrorCode::Truncated, name + ": point data offset " + std::to_string(point_data_offset) +
                                          " past the end of the data " + std::to_string(end));
  }
  LazChunkTable& table = layout->table;
  const LazCompressor compressor = layout->vlr.compressor;
  if (compressor == LazCompressor::Pointwise) {
    // One stream over all points, from the point data start to its end.
    if (point_count != 0) {
      table.offsets = {point_data_offset};
      table.sizes = {end - point_data_offset};
      table.point_counts = {point_count};
      table.first_points = {0};
    }
    table.table_offset = end;
  } else if (compressor == LazCompressor::PointwiseChunked || compressor == LazCompressor::LayeredChunked) {
    table = chunk_table_of(*layout->source, layout->vlr, point_data_offset, point_count, end, layout->notes);
  } else {
    throw Error(ErrorCode::VersionUnsupported,
                name + ": LAZ compressor " + std::to_string(static_cast<int>(compressor)));
  }
  layout_ = std::move(layout);
}

LazRecordReader::~LazRecordReader() {
  if (!ahead_) return;
  try {
    ahead_->finish();
  } catch (...) {
    // The batch nobody will read failed: nothing to report it to.
  }
}

LazRecordReader::LazRecordReader(LazRecordReader&&) noexcept = default;

LazRecordReader& LazRecordReader::operator=(LazRecordReader&& other) noexcept {
  if (this != &other) {
    // The batch in flight refers to this reader's buffers: let it land.
    if (ahead_) {
      try {
        ahead_->finish();
      } catch (...) {
      }
    }
    layout_ = std::move(other.layout_);
    ahead_ = std::move(other.ahead_);
    batch_ = std::move(other.batch_);
    batch_first_ = other.batch_first_;
    batch_index_ = other.batch_index_;
    batch_offset_ = other.batch_offset_;
    next_chunk_ = other.next_chunk_;
    selection_ = std::move(other.selection_);
  }
  return *this;
}

const LazChunkTable& LazRecordReader::chunks() const { return layout_->table; }
std::uint64_t LazRecordReader::point_count() const { return layout_->point_count; }
std::uint16_t LazRecordReader::record_length() const { return layout_->record_length; }
const LazVlr& LazRecordReader::vlr() const { return layout_->vlr; }
const std::vector<std::string>& LazRecordReader::notes() const { return layout_->notes; }

void LazRecordReader::decode_chunk(std::size_t i, std::vector<std::uint8_t>& records) const {
  layout_->decode(i, records);
}

void LazRecordReader::seek_chunk(std::size_t i) {
  try {
    ahead_->finish();
  } catch (const Error&) {
    // The batch being dropped does not matter; chunk i is decoded afresh.
  }
  batch_.clear();
  batch_index_ = batch_offset_ = 0;
  next_chunk_ = std::min(i, positions());
  batch_first_ = next_chunk_;
}

void LazRecordReader::select_chunks(std::vector<std::size_t> chunks) {
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    if (chunks[k] >= layout_->table.size() || (k > 0 && chunks[k] <= chunks[k - 1])) {
      throw Error(ErrorCode::InvalidArgument, layout_->source->name() + ": chunk selection is not increasing " +
                                                  "chunk indices below " + std::to_string(layout_->table.size()));
    }
  }
  seek_chunk(0);
  selection_ = std::make_shared<const std::vector<std::size_t>>(std::move(chunks));
}

std::size_t LazRecordReader::positions() const {
  return selection_ ? selection_->size() : layout_->table.size();
}

void LazRecordReader::next_batch() {
  const std::size_t chunk_count = positions();
  batch_index_ = batch_offset_ = 0;
  if (ahead_->running) {
    try {
      ahead_->finish();
    } catch (...) {
      // A later read() decodes these chunks again and meets the same
      // error, rather than skipping them.
      batch_.clear();
      next_chunk_ = ahead_->first;
      throw;
    }
    batch_.swap(ahead_->chunks);
    batch_first_ = ahead_->first;
  } else {
    std::vector<std::vector<std::uint8_t>> chunks(std::min(batch_chunks(), chunk_count - next_chunk_));
    batch_.clear();
    decode_range(*layout_, selection_.get(), next_chunk_, chunks);
    batch_.swap(chunks);
    batch_first_ = next_chunk_;
    next_chunk_ += batch_.size();
  }
  // Start on the following batch while this one is handed out.
  if (next_chunk_ < chunk_count) {
    Prefetch& p = *ahead_;
    p.chunks.resize(std::min(batch_chunks(), chunk_count - next_chunk_));
    p.first = next_chunk_;
    next_chunk_ += p.chunks.size();
    p.running = true;
    p.group.run([layout = layout_, selection = selection_, &p] {
      decode_range(*layout, selection.get(), p.first, p.chunks);
    });
  }
}

std::size_t LazRecordReader::read(std::span<std::uint8_t> out, std::size_t max_points) {
  const std::size_t length = layout_->record_length;
  const std::size_t want = std::min(max_points, out.size() / length);
  std::size_t done = 0;
  while (done < want) {
    if (batch_index_ >= batch_.size()) {
      if (!ahead_->running && next_chunk_ >= positions()) break;
      next_batch();
      continue;
    }
    auto& chunk = batch_[batch_index_];
    const std::size_t available = (chunk.size() - batch_offset_) / length;
    const std::size_t take = std::min(available, want - done);
    std::memcpy(out.data() + done * length, chunk.data() + batch_offset_, take * length);
    done += take;
    batch_offset_ += take * length;
    if (batch_offset_ >= chunk.size()) {
      chunk.clear();  // keeps its capacity for a later batch
      ++batch_index_;
      batch_offset_ = 0;
    }
  }
  return done;
}

}  // namespace sspc::io::laz
