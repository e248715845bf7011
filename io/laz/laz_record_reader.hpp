#pragma once
// LAZ point records back to the raw LAS records they compress: the bytes
// an uncompressed LAS file holds at its point data, record_length each.
// Chunks are read with positioned reads and decoded a few per thread
// ahead in parallel (oneTBB), so memory stays at a handful of chunks
// whatever the file size. Point formats 0-5 decode here (items versions 1
// and 2); 6-10 go to the layered chunk codec when it is built in.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/laz/laz_chunk_table.hpp"
#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

class LazRecordReader {
 public:
  // `vlr` as decode_laz_vlr gave it for this point format and record
  // length; `data_end` bounds the point data (the first EVLR, or the file
  // size when larger). Reads and checks the chunk table (a pointwise file
  // is one chunk of all points). A table that is missing or fails its
  // checks is rebuilt by reading the chunks when they are of a fixed size
  // (see laz_chunk_scan.hpp and notes()). Throws Corrupted, Truncated or
  // VersionUnsupported naming the file, and the chunk where one is at fault.
  LazRecordReader(std::shared_ptr<const ByteSource> source, std::uint64_t point_data_offset,
                  std::uint64_t point_count, std::uint16_t record_length, std::uint8_t point_format,
                  LazVlr vlr, std::uint64_t data_end = std::numeric_limits<std::uint64_t>::max());
  ~LazRecordReader();
  LazRecordReader(LazRecordReader&&) noexcept;
  LazRecordReader& operator=(LazRecordReader&&) noexcept;

  // Fills `out` with up to `max_points` records (out.size() bounds them
  // too) in file order; returns how many, 0 at the end. While the caller
  // works on one batch of chunks the next one decodes in the background.
  std::size_t read(std::span<std::uint8_t> out, std::size_t max_points);

  // Decodes chunk `i` alone into `records` (resized to its point count
  // times the record length). Thread-safe: any chunks, any threads.
  void decode_chunk(std::size_t i, std::vector<std::uint8_t>& records) const;

  // Makes the next read() start at chunk `i` (random access by chunk).
  // With a selection, `i` counts the selected chunks.
  void seek_chunk(std::size_t i);

  // Makes read() hand out only these chunks (increasing indices, each
  // below chunks().size(), else InvalidArgument), from the first of them:
  // a region read of a file indexed by chunk (COPC).
  void select_chunks(std::vector<std::size_t> chunks);

  const LazChunkTable& chunks() const;
  std::uint64_t point_count() const;
  std::uint16_t record_length() const;
  const LazVlr& vlr() const;
  // What the reader had to work around: a chunk table missing or failing
  // its checks, rebuilt by reading the chunks (one note), else none.
  const std::vector<std::string>& notes() const;

  struct Layout;    // what decoding a chunk needs, shared with background work
  struct Prefetch;  // the batch decoding ahead

 private:
  void next_batch();
  std::size_t positions() const;  // chunks read() hands out


  std::shared_ptr<const Layout> layout_;
  std::unique_ptr<Prefetch> ahead_;
  // Decoded chunks being handed out: batch_[k] is chunk batch_first_ + k.
  std::vector<std::vector<std::uint8_t>> batch_;
  std::size_t batch_first_ = 0, batch_index_ = 0, batch_offset_ = 0;
  std::size_t next_chunk_ = 0;  // first chunk not in batch_ nor ahead_
  // The chunks read() hands out, in order; null: all of them. With one,
  // batch_first_ and next_chunk_ are positions in it.
  std::shared_ptr<const std::vector<std::size_t>> selection_;
};

}  // namespace sspc::io::laz
