#pragma once
// Raw LAS point records to LAZ point data: records come in blocks of any
// size, are cut into chunks (50,000 points by default), and the chunks are
// coded in parallel (oneTBB), a few per thread at a time, and handed to
// the sink in file order. The sink receives, in order: the 8-byte chunk
// table offset placeholder, every chunk, and at finish() the chunk table.
// The caller owns the file and its header: it puts the returned VLR among
// the header's VLRs and patches the returned offset (i64) into the first
// 8 bytes of the point data.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "io/laz/laz_items.hpp"
#include "io/laz/laz_vlr.hpp"

namespace sspc::io::laz {

struct LazWriteResult {
  LazVlr vlr;
  std::uint64_t chunk_table_offset = 0;  // file offset: point_data_offset + bytes before the table
  std::uint64_t bytes_written = 0;       // everything handed to the sink
  std::uint64_t point_count = 0;
};

class LazRecordWriter {
 public:
  using Sink = std::function<void(std::span<const std::uint8_t>)>;

  // point_format 0..3 or 6..10 (4 and 5, wave packets, are refused with
  // VersionUnsupported), record_length at least the format's; the point
  // data will start at `point_data_offset` in the file. The VLR the file
  // will need is known from here on (vlr()), so the header can be written
  // before the points.
  LazRecordWriter(std::uint8_t point_format, std::uint16_t record_length, Sink sink,
                  std::uint64_t point_data_offset = 0,
                  std::uint32_t chunk_size = kLazDefaultChunkSize);

  // Appends `point_count` records (record_length bytes each) from `records`.
  void write(std::span<const std::uint8_t> records, std::size_t point_count);
  // Codes what is left, writes the chunk table; the writer is then spent.
  LazWriteResult finish();

  const LazVlr& vlr() const { return vlr_; }

 private:
  void flush_chunks(std::size_t chunks);
  std::vector<std::uint8_t> encode_chunk(std::span<const std::uint8_t> records, std::size_t points) const;

  LazVlr vlr_;
  std::uint16_t record_length_;
  Sink sink_;
  std::uint64_t point_data_offset_;
  std::uint32_t chunk_size_;
  std::vector<std::uint8_t> pending_;  // records not yet coded
  std::vector<std::uint64_t> sizes_, counts_;
  std::uint64_t written_ = 0, points_ = 0;
  bool finished_ = false;
};

}  // namespace sspc::io::laz
