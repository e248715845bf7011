#pragma once
// The chunk table of a LAZ file of fixed-size chunks, rebuilt by reading
// the chunks in sequence, for a file whose own table is missing or
// unusable (a writer that died before finishing leaves the table offset
// at -1 or at the point data start, or no table at all). Chunk k holds the
// VLR's chunk size of points (the last one the rest) and starts where
// chunk k-1 ends: for pointwise chunks, where the arithmetic decoder
// stopped reading after the chunk's last point (a LASzip stream ends
// exactly there, so decoding the chunk measures it); for layered chunks,
// after the layers whose byte counts the chunk's head gives. Chunks of
// variable size cannot be found this way (their point counts are only in
// the table).
#include <cstdint>
#include <optional>

#include "io/byte_source.hpp"
#include "io/laz/laz_chunk_table.hpp"
#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

// The chunks of `point_count` points from `chunks_start` (the point data
// start + 8) on, within `data_end`. When `table_offset` is given (a table
// stands there, version 0, but did not pass its checks) the last chunk
// must end exactly where it starts, else Corrupted: the point count
// disagrees with the chunks. Throws Corrupted or Truncated naming the file and the chunk that
// does not fit, VersionUnsupported for items without a codec, Internal for
// a variable chunk size.
LazChunkTable scan_laz_chunks(const ByteSource& source, const LazVlr& vlr, std::uint64_t chunks_start,
                              std::uint64_t point_count, std::uint64_t data_end,
                              std::optional<std::uint64_t> table_offset);

}  // namespace sspc::io::laz
