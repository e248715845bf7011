#pragma once
// The chunk table of a chunked LAZ file. The point data starts with an
// i64: the file offset of the table (-1 when the writer could not seek
// back; the offset is then in the file's last 8 bytes). The chunks follow
// that i64 back to back. The table: version u32 (0), chunk count u32,
// then one arithmetic stream (IntegerCoder(32 bits, 2 contexts)) of, per
// chunk, its point count (context 0; only when the chunk size is
// variable) and its byte size (context 1), each predicted by the previous
// chunk's.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

struct LazChunkTable {
  std::vector<std::uint64_t> offsets;       // file offset of each chunk's first byte
  std::vector<std::uint64_t> sizes;         // its bytes
  std::vector<std::uint64_t> point_counts;  // its points
  std::vector<std::uint64_t> first_points;  // index of its first point in the file
  std::uint64_t table_offset = 0;           // where the table starts
  std::size_t size() const { return offsets.size(); }
};

// Reads and checks the table of a file whose point data starts at
// `point_data_offset` and whose chunks may extend to `data_end` at most
// (the file size, or the first EVLR). Offsets increase, every chunk lies
// within [point data + 8, table offset] and the counts sum to
// `point_count`, else Corrupted or Truncated naming the file and chunk.
LazChunkTable read_laz_chunk_table(const ByteSource& source, std::uint64_t point_data_offset,
                                   std::uint64_t point_count, std::uint32_t chunk_size,
                                   std::uint64_t data_end);

// Where the table starts, as the i64 at the point data start (or, when
// that is -1, the file's last 8 bytes) says: checked to lie within the
// point data, else Corrupted or Truncated naming the file.
std::uint64_t locate_laz_chunk_table(const ByteSource& source, std::uint64_t point_data_offset,
                                    std::uint64_t data_end);

// The table from its bytes (`table`, from the version field on, may run
// past the table's end), for chunks starting at `chunks_start` and ending
// by `table_offset`; `name` is for messages.
LazChunkTable decode_laz_chunk_table(std::span<const std::uint8_t> table, std::uint64_t chunks_start,
                                     std::uint64_t table_offset, std::uint64_t point_count,
                                     std::uint32_t chunk_size, const std::string& name);

// The table bytes for chunks of `sizes` bytes and `point_counts` points
// (written only when `variable`).
std::vector<std::uint8_t> encode_laz_chunk_table(std::span<const std::uint64_t> sizes,
                                                 std::span<const std::uint64_t> point_counts,
                                                 bool variable);

}  // namespace sspc::io::laz
