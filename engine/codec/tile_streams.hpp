#pragma once
// Entropy coding of the per-seed records of one tile, one independent
// range-coded stream per kind of data (so each can be measured and a
// corrupt stream is named). Encoder and decoder mirror each other.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <optional>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/direct_stream.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

enum class TileStream : int { Seeds, Frames, Supports, Coefficients, Densities, Direct };
constexpr int kTileStreamCount = 6;
// Parameters without a direct layer (direct_step == 0, containers of
// version 2) have no direct stream and no direct count.
int tile_stream_count(const CodecParameters& params);
const char* tile_stream_name(TileStream s);

// Bounds what a hostile payload can make the decoder allocate.
constexpr std::uint64_t kMaxSeedsPerTile = 1u << 20;

// What a tile payload holds after its header.
struct TileContent {
  std::vector<SeedRecord> records;
  // Encoding: canonical order in their window (direct_lattice.hpp);
  // decoding: the stream's order (canonical, or the input's for form 5).
  std::vector<DirectCell> direct;
  // Encoding: the same cells in the input's order, each where its first
  // input point lies, tried as direct form 5 (empty: not tried).
  std::vector<DirectCell> direct_in_input_order;
  // x, y, z of direct points themselves. Encoding: the points the cells came
  // from (with the cell of each), which may go as a sensor's sweeps instead
  // when the parameters allow it and that is smaller (direct_stream.hpp);
  // decoding: the swept points, beside the cells.
  std::vector<double> direct_xyz;
  std::vector<DirectCell> direct_point_cells;
  // Encoding: where sweeps of direct_xyz are tried around, in turn.
  std::vector<SensorPose> sensors;
  // Encoding: the input points coded directly, before cells merge them and
  // sweeps drop them. Decoding: the points to add among the direct ones
  // (DirectHead::filled).
  std::size_t direct_input_points = 0;
  std::size_t direct_filled = 0;
  // Kept points (CodecParameters::kept_points) decoded in their input
  // order rather than the cells' (engine/codec/kept_points.hpp).
  bool in_input_order = false;
  // Decoded: cells and swept points.
  std::size_t direct_count() const { return direct.size() + direct_xyz.size() / 3; }
  // Seed records and lattice cells alone, nothing swept.
  static TileContent of(std::vector<SeedRecord> records, std::vector<DirectCell> cells = {}) {
    TileContent c;
    c.records = std::move(records);
    c.direct = std::move(cells);
    return c;
  }
};

// How far a sample of a tile's own input points lies from the points the
// decoder makes of the tile: every kErrorSampleStride-th own point, its
// distance to the nearest surface point or, when it is coded directly, to
// its cell's decoded point (a sensor sweep decodes within the same bound).
// Points farther than `far_distance` from both count in `far` only: dropped
// outliers, mostly.
struct SampledError {
  static constexpr std::size_t kErrorSampleStride = 64;
  std::size_t samples = 0;  // within far_distance
  double squared_sum = 0;
  double max = 0;
  std::size_t far = 0;
  double far_distance = 0;

  bool operator==(const SampledError&) const = default;
  void add(const SampledError& other) {
    samples += other.samples;
    squared_sum += other.squared_sum;
    max = std::max(max, other.max);
    far += other.far;
    far_distance = std::max(far_distance, other.far_distance);
  }
};

struct EncodedTile {
  std::vector<std::uint8_t> payload;
  std::array<std::size_t, kTileStreamCount> stream_bytes{};
  std::size_t seeds = 0;  // in the payload
  std::size_t direct_points = 0;
  std::size_t swept_points = 0;  // of those, coded as a sensor's sweeps
  // The points the decoder samples from the payload's patches (code_tile
  // sets it; 0 from encode_tile_streams alone): its own surface, so a caller
  // knows the tile decodes to points without decoding it.
  std::size_t surface_points = 0;
  // Those points themselves (3 doubles each, in the decoder's order) when
  // code_tile was asked to keep them: what attributes are coded on, without
  // decoding the payload again.
  std::vector<double> surface;
  // With keep_direct (TileEncoder::finish), the direct points as the decoder
  // makes them of the payload at the stored density, when it codes them as
  // cells alone (no sweeps, whose decoded points only a decode gives); none
  // otherwise. Attributes follow `surface` with them.
  std::optional<std::vector<double>> direct;
  SampledError achieved;  // set by TileEncoder::finish
  // Set by encode_tile_streams: the direct stream codes its cells alone, and
  // the decoder adds this many filled points beside them.
  bool direct_cells_only = false;
  // Those cells decode in the input's order (direct form 5), not canonical.
  bool direct_in_input_order = false;
  std::size_t direct_filled = 0;
};

// The direct cells must fit one window of at most kMaxDirectDepth levels.
// run: how the streams are coded, at once or in turn (the bytes are the same).
EncodedTile encode_tile_streams(const TileContent& content, const CodecParameters& params,
                                const PieceRunner& run = {});

// The bytes of a coefficient stream of these codes, in this order, over a
// dictionary of `atoms` atoms: what a file would spend on them.
std::size_t coefficient_stream_bytes(std::span<const QuantizedCode> codes, int atoms);

// Throws Corrupted / Truncated / LimitExceeded naming `context` and the stream.
TileContent decode_tile_streams(std::span<const std::uint8_t> payload, const CodecParameters& params,
                                const std::string& context);

struct TileStreamHead {
  std::size_t seeds = 0;
  DirectHead direct;
  std::array<std::size_t, kTileStreamCount> sizes{};
  bool in_input_order = false;  // kept points in their input order (TileContent::in_input_order)
};

// Counts and stream sizes as the head of `streams` declares them (the
// stream bytes themselves need not be present).
TileStreamHead tile_stream_head(std::span<const std::uint8_t> streams, const CodecParameters& params,
                                const std::string& context);

// The length of the whole tile payload (tile header included) that `head`
// begins, as its head declares it: the tile header, the head's own bytes
// and the streams they declare (kept points: kept_points.hpp's head and its
// streams). Only the start need be in `head`: Truncated when the head is
// not all there, Corrupted / LimitExceeded as tile_stream_head. For finding
// where a frame ends in a file whose tile index is lost; nothing here
// proves the streams (decoding does).
std::uint64_t tile_payload_size(std::span<const std::uint8_t> head, const CodecParameters& params,
                                const std::string& context);

}  // namespace sspc::engine
