#include "engine/codec/direct_stream.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "engine/codec/cell_sequence.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// Near points go as cells, the rest as sweeps, split at these quantiles of
// the points' ranges from the sensor: dense rings near it fill lattice
// cells, sparse far ones do not.
constexpr std::array<double, 3> kSplitQuantiles = {0.5, 0.7, 0.9};
// Sweeps of every point are tried against this many times the cells'
// bytes: a frame they come that near to may sweep its far rings smaller.
constexpr double kSplitTrialShare = 1.5;

std::size_t stream_size(const RangeEncoder& enc) { return RangeEncoder(enc).finish().size(); }

struct Candidate {
  RangeEncoder enc;
  DirectHead head;
  std::size_t bytes;
};

double sweep_error(const CodecParameters& params) {
  // The lattice step keeps a bound's slack for float output; sweeps keep it too.
  return params.error_bound ? params.direct_error * (1 - kOutputSlack) : params.direct_error;
}

DirectForm swept_form(const SensorPose& sensor, bool split) {
  if (sensor.tilted()) return split ? DirectForm::TiltedSplit : DirectForm::TiltedSweeps;
  return split ? DirectForm::Split : DirectForm::Sweeps;
}

// The points nearer than `threshold` to the sensor as cells, the others as
// sweeps after them (at the bin width the whole set swept best with), when
// that beats `best`.
std::optional<Candidate> split_at(const RangeEncoder& start, const DirectPoints& points, const SweepPoints& swept,
                                  const std::vector<double>& ranges, double threshold,
                                  const CodecParameters& params, std::size_t best, double bin_degrees) {
  std::vector<DirectCell> near;
  std::vector<bool> far(ranges.size());
  std::size_t far_count = 0;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    far[i] = !(ranges[i] < threshold);
    if (far[i]) ++far_count;
    else near.push_back(points.point_cells[i]);
  }
  if (near.empty() || far_count < kMinSweepPoints) return std::nullopt;
  const DirectWindow window = window_of(near);
  canonical_order(near, window);
  Candidate c{start, {}, 0};
  encode_window_cells(c.enc, near, window);
  if (stream_size(c.enc) >= best) return std::nullopt;
  const std::size_t count = encode_sensor_sweep(c.enc, swept.subset(far), {sweep_error(params), best, bin_degrees}).count;
  if (count == 0) return std::nullopt;
  c.head = {near.size() + count, swept_form(swept.pose(), true), near.size(), window, 0};
  c.bytes = stream_size(c.enc);
  return c;
}

std::vector<double> sensor_ranges(std::span<const double> xyz, const std::array<double, 3>& sensor) {
  std::vector<double> ranges(xyz.size() / 3);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (xyz[3 * i + a] - sensor[a]) * (xyz[3 * i + a] - sensor[a]);
    ranges[i] = std::sqrt(d2);
  }
  return ranges;
}

// The ranges at the split quantiles: each the value a full sort puts at
// its place, found by selection (the quantiles rise, so each selects
// among what lies above the last).
std::array<double, kSplitQuantiles.size()> split_thresholds(std::vector<double> ranges) {
  std::array<double, kSplitQuantiles.size()> out{};
  auto from = ranges.begin();
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto at = ranges.begin() + static_cast<std::ptrdiff_t>(kSplitQuantiles[k] * static_cast<double>(ranges.size() - 1));
    std::nth_element(from, at, ranges.end());
    out[k] = *at;
    from = at;
  }
  return out;
}

// Sweeps around `sensor`, of every point and split, into `best` when smaller.
void try_sensor(Candidate& best, const RangeEncoder& enc, const DirectPoints& points, const SensorPose& sensor,
                std::size_t cell_bytes, const CodecParameters& params, const PieceRunner& run) {
  RangeEncoder swept = enc;
  const auto budget = static_cast<std::size_t>(kSplitTrialShare * static_cast<double>(cell_bytes));
  const SweepPoints all(points.xyz, sensor, params.direct_step);
  const SweepResult whole = encode_sensor_sweep(swept, all, {sweep_error(params), budget, 0});
  if (whole.count == 0) return;
  const std::size_t swept_bytes = stream_size(swept);
  if (swept_bytes < best.bytes) best = {swept, {whole.count, swept_form(sensor, false), 0, {}, 0}, swept_bytes};
  const std::vector<double> ranges = sensor_ranges(points.xyz, sensor.origin);
  const auto thresholds = split_thresholds(ranges);
  // The splits side by side, each against the best form so far; the
  // smallest wins, the earlier quantile on a tie.
  std::array<std::optional<Candidate>, kSplitQuantiles.size()> splits;
  run_pieces(run, splits.size(), [&](std::size_t k) {
    splits[k] = split_at(enc, points, all, ranges, thresholds[k], params, best.bytes, whole.bin_degrees);
  });
  for (auto& c : splits)
    if (c && c->bytes < best.bytes) best = std::move(*c);
}

// Form 5: the first cell's offset in the window, L raw bits an axis, then
// each later cell from the one before (steps, which the window's offset
// leaves alone).
// False once it has emitted more than `budget` bytes.
bool encode_in_sequence(RangeEncoder& enc, std::span<const DirectCell> cells, const DirectWindow& window,
                        std::size_t budget) {
  for (int a = 0; a < 3; ++a)
    if (window.depth > 0) enc.encode_raw_bits(cells[0][a] - window.offset[a], window.depth);
  return encode_cell_steps(enc, cells, ZPrediction::Adaptive, budget);
}

std::vector<DirectCell> decode_in_sequence(RangeDecoder& dec, std::size_t count, const DirectWindow& window) {
  DirectCell first{};
  for (int a = 0; a < 3; ++a)
    if (window.depth > 0) first[a] = dec.decode_raw_bits(window.depth);
  std::vector<DirectCell> cells = decode_cell_steps(dec, first, count, (std::uint64_t{1} << window.depth) - 1,
                                                 ZPrediction::Adaptive);
  for (DirectCell& c : cells)
    for (int a = 0; a < 3; ++a) c[a] += window.offset[a];
  return cells;
}

}  // namespace

const char* direct_form_name(DirectForm form) {
  switch (form) {
    case DirectForm::Cells: return "cells";
    case DirectForm::Sweeps: return "sweeps";
    case DirectForm::Split: return "cells and sweeps";
    case DirectForm::TiltedSweeps: return "sweeps of a tilted sensor";
    case DirectForm::TiltedSplit: return "cells and sweeps of a tilted sensor";
    case DirectForm::Sequence: return "cells in the input's order";
  }
  return "unknown";
}

void write_direct_head(ByteWriter& w, const DirectHead& head, const CodecParameters& params) {
  w.write_varint(head.count);
  if (head.count == 0) return;
  if (params.direct_point_fill) w.write_varint(head.filled);
  else if (head.filled > 0)
    throw Error(ErrorCode::Internal, "tile encoder: filled direct points without parameters that allow them");
  if (params.direct_sweeps) {
    w.write_varint(static_cast<std::uint64_t>(head.form));
    if (is_split(head.form)) w.write_varint(head.cells);
  } else if (head.form != DirectForm::Cells) {
    throw Error(ErrorCode::Internal, "tile encoder: sweeps without parameters that allow them");
  }
  if (is_swept_only(head.form)) return;
  for (const std::uint64_t o : head.window.offset) w.write_varint(o);
  w.write_varint(static_cast<std::uint64_t>(head.window.depth));
}

DirectHead read_direct_head(ByteReader& r, const CodecParameters& params) {
  DirectHead head;
  head.count = r.read_count(kMaxDirectPointsPerTile, "direct point count");
  head.cells = head.count;
  if (head.count == 0) return head;
  if (params.direct_point_fill)
    head.filled = r.read_count(kMaxDirectPointsPerTile - head.count, "direct filled point count");
  if (params.direct_sweeps) {
    const std::uint64_t form = r.read_count(static_cast<std::uint64_t>(DirectForm::Sequence), "direct form");
    head.form = static_cast<DirectForm>(form);
    if (is_swept_only(head.form)) head.cells = 0;
    if (is_split(head.form)) {
      head.cells = r.read_count(head.count - 1, "direct cell count");
      if (head.cells == 0)
        throw Error(ErrorCode::Corrupted, r.context() + ": a direct stream split into cells and sweeps has no cells");
    }
  }
  if (is_swept_only(head.form)) return head;
  for (std::uint64_t& o : head.window.offset) o = r.read_count(kMaxDirectCell, "direct window offset");
  head.window.depth = static_cast<int>(r.read_count(kMaxDirectDepth, "direct window depth"));
  return head;
}

DirectHead encode_direct_stream(RangeEncoder& enc, const DirectPoints& points, const CodecParameters& params,
                                const PieceRunner& run) {
  Candidate best{enc, {points.cells.size(), DirectForm::Cells, points.cells.size(), window_of(points.cells), 0}, 0};
  if (points.cells.empty()) return best.head;
  if (best.head.window.depth > kMaxDirectDepth)
    throw Error(ErrorCode::Internal, "tile encoder: direct points span too wide a window");
  encode_window_cells(best.enc, points.cells, best.head.window);
  best.bytes = stream_size(best.enc);
  if (params.direct_sweeps && points.in_input_order.size() == points.cells.size() &&
      points.cells.size() >= kMinSequenceCells) {
    // Bytes only grow: a trial past the cells' size is over.
    Candidate sequence{enc, best.head, 0};
    sequence.head.form = DirectForm::Sequence;
    if (encode_in_sequence(sequence.enc, points.in_input_order, sequence.head.window, best.bytes)) {
      sequence.bytes = stream_size(sequence.enc);
      if (sequence.bytes < best.bytes) best = std::move(sequence);
    }
  }
  const std::size_t count = points.xyz.size() / 3;
  if (params.direct_sweeps && count > 0 && count <= kMaxDirectPointsPerTile) {
    const std::size_t cell_bytes = best.bytes;
    for (const SensorPose& sensor : points.sensors) try_sensor(best, enc, points, sensor, cell_bytes, params, run);
  }
  enc = std::move(best.enc);
  // Each input point is within the direct error of the one cell or swept
  // point that stands for it; the decoder puts the rest back beside them.
  if (params.direct_point_fill && points.input_points > best.head.count)
    best.head.filled = std::min<std::size_t>(points.input_points - best.head.count,
                                             kMaxDirectPointsPerTile - best.head.count);
  return best.head;
}

DecodedDirect decode_direct_stream(RangeDecoder& dec, const DirectHead& head, const CodecParameters& params) {
  DecodedDirect out;
  out.cells = head.form == DirectForm::Sequence ? decode_in_sequence(dec, head.cells, head.window)
                                                : decode_window_cells(dec, head.cells, head.window);
  if (head.swept() > 0) out.swept = decode_sensor_sweep(dec, head.swept(), params.direct_step, is_tilted(head.form));
  return out;
}

}  // namespace sspc::engine
