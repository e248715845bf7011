#pragma once
// One chunk of point formats 0-5: the first record raw, then one
// arithmetic stream over the items of every following record, in item
// order. Decoder and encoder mirror each other; both are reentrant (each
// call owns its models), so chunks code in parallel.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

// Decodes `point_count` records of laz_record_length(items) bytes into
// `records` (at least that many bytes) from `chunk`. A LASzip stream ends
// exactly where its decoder stops reading, so a chunk whose points end
// before its last byte is corrupt too; `exact_end` false waives that for
// a pointwise file's one stream, whose end is not recorded. Throws
// Truncated when the raw record does not fit, Corrupted when the stream
// runs past `chunk` (or ends early), VersionUnsupported for an item
// without a codec, each naming `where`.
void decode_pointwise_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                            std::size_t point_count, std::span<std::uint8_t> records,
                            const ChunkContext& where, bool exact_end = true);

// The chunk bytes of `point_count` records (items version 2).
std::vector<std::uint8_t> encode_pointwise_chunk(const std::vector<LazItem>& items,
                                                 std::span<const std::uint8_t> records,
                                                 std::size_t point_count);

}  // namespace sspc::io::laz
