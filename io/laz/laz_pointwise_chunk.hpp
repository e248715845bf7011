#pragma once
// One chunk of point formats 0-5: the first record raw, then one
// arithmetic stream over the items of every following record, in item
// order. Decoder and encoder mirror each other; chunks code in parallel,
// each thread with codecs of its own.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

// How a chunk's bytes must end. A LASzip stream ends exactly where its
// decoder stops reading, so a chunk of a chunked file whose points end
// before its last byte is corrupt (Exact). A pointwise file's one stream
// has no recorded end, and a chunk looked for without a chunk table is
// given all the bytes that may hold it (Open): the decoder then says where
// it ended.
enum class ChunkEnd { Exact, Open };

// The item codecs of one record layout, made once and reset at each chunk
// start: a reader decodes chunk after chunk with one of these per thread,
// so models are built once, not per chunk. Not thread-safe itself.
class PointwiseChunkDecoder {
 public:
  // Throws VersionUnsupported for an item without a codec.
  explicit PointwiseChunkDecoder(const std::vector<LazItem>& items);
  ~PointwiseChunkDecoder();
  PointwiseChunkDecoder(PointwiseChunkDecoder&&) noexcept;
  PointwiseChunkDecoder& operator=(PointwiseChunkDecoder&&) noexcept;

  // Decodes `point_count` records of record_length() bytes into `records`
  // (at least that many bytes) from `chunk`; returns how many bytes of
  // `chunk` the records took (the raw first record and the stream). Throws
  // Truncated when the raw record does not fit, Corrupted when the stream
  // runs past `chunk` (or, with ChunkEnd::Exact, ends early), each naming
  // `where`.
  std::size_t decode(std::span<const std::uint8_t> chunk, std::size_t point_count,
                     std::span<std::uint8_t> records, const ChunkContext& where,
                     ChunkEnd end = ChunkEnd::Exact);
  std::size_t record_length() const { return record_length_; }

 private:
  struct Slot;
  std::vector<Slot> slots_;
  std::size_t record_length_ = 0;
};

// One chunk with codecs of its own (see PointwiseChunkDecoder::decode);
// `exact_end` false is ChunkEnd::Open. Throws VersionUnsupported for an
// item without a codec, naming `where`.
void decode_pointwise_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                            std::size_t point_count, std::span<std::uint8_t> records,
                            const ChunkContext& where, bool exact_end = true);

// The chunk bytes of `point_count` records (items version 2).
std::vector<std::uint8_t> encode_pointwise_chunk(const std::vector<LazItem>& items,
                                                 std::span<const std::uint8_t> records,
                                                 std::size_t point_count);

}  // namespace sspc::io::laz
