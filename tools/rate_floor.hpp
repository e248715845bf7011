#pragma once
// Where a larger --error stops lowering a file's rate, as `sspc info` and the
// compressor's summary say it (docs/results.md, "where `--error` stops").
// While a default R has not reached its cap, a larger --error also widens R
// and so cuts every patch's seed, frame, support and density; only with R
// held (at its cap, or given by --radius) are the coefficients, and the
// direct points once the error sets their distance, all it can still lower.
#include <array>
#include <cstdint>
#include <string>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_streams.hpp"

namespace sspc::tools {

// A file's bytes by tile stream: what `info` reads from the tile heads, or
// what the encoder counted.
struct CodedBytes {
  std::array<std::uint64_t, engine::kTileStreamCount> streams{};
  std::uint64_t file = 0;
  std::uint64_t direct_points = 0;
};

// What R does under a larger --error.
enum class RadiusReach {
  Given,    // --radius: it stays
  AtCap,    // the error's growth is at its cap
  Growing,  // it still widens, up to radius_growth.stop_error
  Unknown,  // the parameters do not say (a file's from before "SPP6", or the surface rule short of its steps)
};

struct ErrorReach {
  RadiusReach radius = RadiusReach::Unknown;
  // The bytes a larger --error can lower: the coefficients, the direct
  // points once `moving` is passed, and while R grows every patch's bytes.
  std::uint64_t bytes = 0;
  std::uint64_t coefficient_bytes = 0;  // with the direct points when `direct`
  std::uint64_t patch_bytes = 0;        // seeds, frames, supports, densities
  bool direct = false;                  // the direct points follow the error
  double moving = 0;                    // the --error from which they would (infinite: none)
  // The coefficients (and direct points) are under a fifth of the file:
  // a line is worth printing.
  bool few_coefficients = false;
  // No more than those can fall: few_coefficients with R held. With R
  // unknown, what holds if R is held.
  bool floor = false;
};

ErrorReach error_reach(const engine::CodecParameters& p, const CodedBytes& b);

// The line's text (without its label), or "" when there is nothing to say:
// kept points, or most bytes still following the error.
std::string rate_floor_text(const engine::CodecParameters& p, const CodedBytes& b, const ErrorReach& r);

}  // namespace sspc::tools
