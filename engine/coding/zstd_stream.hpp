#pragma once
// One-shot zstd frames for streams that a general-purpose compressor codes
// better than the adaptive models (or that need no model at all).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sspc::engine {

// A single frame that records its content size; level in
// [ZSTD_minCLevel(), ZSTD_maxCLevel()], else InvalidArgument. Deterministic
// for a given zstd version (single-threaded, no dictionary).
std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> bytes,
                                        int level);

// Exactly one frame spanning all of `frame`. Its declared content size is
// checked against max_size before anything is allocated (LimitExceeded);
// frames without a declared size, trailing bytes and every zstd error are
// Corrupted. `context` names the stream in messages.
std::vector<std::uint8_t> zstd_decompress(std::span<const std::uint8_t> frame,
                                          std::size_t max_size,
                                          const char* context);

}  // namespace sspc::engine
