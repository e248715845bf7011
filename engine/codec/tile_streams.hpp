#pragma once
// Entropy coding of the per-seed records of one tile, one independent
// range-coded stream per kind of data (so each can be measured and a
// corrupt stream is named). Encoder and decoder mirror each other.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/seed_record.hpp"

namespace sspc::engine {

enum class TileStream : int { Seeds, Frames, Supports, Coefficients, Densities };
constexpr int kTileStreamCount = 5;
const char* tile_stream_name(TileStream s);

// Bounds what a hostile payload can make the decoder allocate.
constexpr std::uint64_t kMaxSeedsPerTile = 1u << 20;

struct EncodedTile {
  std::vector<std::uint8_t> payload;
  std::array<std::size_t, kTileStreamCount> stream_bytes{};
};

EncodedTile encode_tile_streams(std::span<const SeedRecord> records,
                                const CodecParameters& params);

// Throws Corrupted / Truncated / LimitExceeded naming `context` and the stream.
std::vector<SeedRecord> decode_tile_streams(std::span<const std::uint8_t> payload,
                                            const CodecParameters& params,
                                            const std::string& context);

// Sizes of the streams as the head of `streams` declares them (the stream
// bytes themselves need not be present).
std::array<std::size_t, kTileStreamCount> tile_stream_sizes(
    std::span<const std::uint8_t> streams, const std::string& context);

}  // namespace sspc::engine
