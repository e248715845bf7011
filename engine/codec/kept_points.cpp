#include "engine/codec/kept_points.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>

#include "engine/coding/byte_stream.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "engine/coding/residual_model.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

// Copies of a cell beyond the first, coded per cell in the cells' order:
// a "repeated" bit, then the copies beyond the second. Both in the context
// of whether the cell before was repeated: duplicates and the returns of one
// pulse come in runs.
class RepeatModels {
 public:
  void encode(RangeEncoder& e, std::uint32_t repeats) {
    e.encode(repeats > 0, repeated_[previous_]);
    if (repeats > 0) more_[previous_].encode(e, repeats - 1);
    previous_ = repeats > 0 ? 1 : 0;
  }
  std::uint32_t decode(RangeDecoder& d) {
    std::uint32_t repeats = 0;
    if (d.decode(repeated_[previous_])) repeats = 1 + more_[previous_].decode(d);
    previous_ = repeats > 0 ? 1 : 0;
    return repeats;
  }

 private:
  std::array<BitModel, 2> repeated_{};
  std::array<UnsignedIntModel, 2> more_{};
  int previous_ = 0;
};

// Windows are the occupied blocks of 2^21 cells a side, in ascending
// (z, y, x) order of their block.
using BlockKey = std::array<std::uint64_t, 3>;

BlockKey block_of(const DirectCell& c) {
  return {c[2] >> kMaxDirectDepth, c[1] >> kMaxDirectDepth, c[0] >> kMaxDirectDepth};
}

void write_window(ByteWriter& w, std::size_t cells, const DirectWindow& window) {
  w.write_varint(cells);
  for (int a = 0; a < 3; ++a) w.write_varint(window.offset[a]);
  w.write_varint(static_cast<std::uint64_t>(window.depth));
}

// Cells in Morton order, window by window, with their repeats.
void encode_in_lattice_order(const std::vector<DirectCell>& cells, ByteWriter& w, KeptPoints& out) {
  const std::size_t n = cells.size();
  out.order.resize(n);
  std::iota(out.order.begin(), out.order.end(), 0u);
  std::stable_sort(out.order.begin(), out.order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return block_of(cells[a]) < block_of(cells[b]); });
  ByteWriter windows;
  std::size_t window_count = 0;
  RangeEncoder cell_coder;
  std::vector<std::uint32_t> repeats;
  for (std::size_t begin = 0; begin < n;) {
    const BlockKey block = block_of(cells[out.order[begin]]);
    std::size_t end = begin + 1;
    while (end < n && block_of(cells[out.order[end]]) == block) ++end;
    std::vector<DirectCell> mine(end - begin);
    for (std::size_t k = begin; k < end; ++k) mine[k - begin] = cells[out.order[k]];
    const DirectWindow window = window_of(mine);
    const auto key = [&](std::uint32_t i) { return window_code(cells[i], window); };
    std::stable_sort(out.order.begin() + static_cast<std::ptrdiff_t>(begin),
                     out.order.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
    std::vector<DirectCell> distinct;
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t i = out.order[k];
      if (k > begin && cells[i] == cells[out.order[k - 1]]) {
        ++repeats.back();
        continue;
      }
      distinct.push_back(cells[i]);
      repeats.push_back(0);
    }
    encode_window_cells(cell_coder, distinct, window);
    write_window(windows, distinct.size(), window);
    ++window_count;
    out.cells += distinct.size();
    begin = end;
  }
  RangeEncoder repeat_coder;
  if (out.cells < n) {
    RepeatModels models;
    for (std::uint32_t r : repeats) models.encode(repeat_coder, r);
  }
  const std::vector<std::uint8_t> cell_bytes = cell_coder.finish();
  const std::vector<std::uint8_t> repeat_bytes = out.cells < n ? repeat_coder.finish() : std::vector<std::uint8_t>{};
  w.write_varint(window_count);
  w.write_bytes(windows.take());
  w.write_varint(cell_bytes.size());
  w.write_varint(repeat_bytes.size());
  w.write_bytes(cell_bytes);
  w.write_bytes(repeat_bytes);
  out.cell_bytes = cell_bytes.size();
  out.repeat_bytes = repeat_bytes.size();
}

// Cells in input order, each from the one before: along x and y, the step
// from the previous cell less the median of the last five steps; along z,
// below. Contexts: the
// width of the axis's last step; for y also that of x's residual, and for z
// that of x's and y's together (a scanner's steps move together).
class SequenceModels {
 public:
  static constexpr int kStepClasses = 11;
  static constexpr int kCrossClasses[3] = {5, 7, 9};

  // The predicted step along x or y: the median of the last kSteps (the
  // last one while fewer were seen).
  std::int64_t prediction(int axis) const {
    const auto& s = steps_[axis];
    if (seen_ < kSteps) return seen_ == 0 ? 0 : s[(seen_ - 1) % kSteps];
    std::array<std::int64_t, kSteps> sorted = s;
    std::nth_element(sorted.begin(), sorted.begin() + kSteps / 2, sorted.end());
    return sorted[kSteps / 2];
  }
  // The predicted z step, once x and y are known: to the z of the nearest
  // in x-y of the last kRecent cells (the most recent of equals), which lies
  // on the same surface more often than the cell just before.
  std::int64_t z_prediction(std::int64_t x, std::int64_t y) const {
    const std::size_t count = std::min(seen_ + 1, kRecent);
    std::size_t best = seen_ % kRecent;
    std::uint64_t best_d = UINT64_MAX;
    for (std::size_t back = 0; back < count; ++back) {
      const std::size_t slot = (seen_ + kRecent - back) % kRecent;
      const std::uint64_t dx = static_cast<std::uint64_t>(x - recent_[slot][0]);
      const std::uint64_t dy = static_cast<std::uint64_t>(y - recent_[slot][1]);
      const std::uint64_t d = dx * dx + dy * dy;  // wraps only for steps past 2^32, harmlessly
      if (d < best_d) {
        best_d = d;
        best = slot;
      }
    }
    return recent_[best][2] - recent_[seen_ % kRecent][2];
  }
  // The predicted step along `axis`, x and y of the point being known.
  std::int64_t predicted(int axis, std::uint64_t x, std::uint64_t y) const {
    return axis < 2 ? prediction(axis) : z_prediction(static_cast<std::int64_t>(x), static_cast<std::int64_t>(y));
  }
  void start(const DirectCell& first) {
    for (int a = 0; a < 3; ++a) recent_[0][a] = static_cast<std::int64_t>(first[a]);
  }
  // The model for `axis` at a point whose earlier axes had these residuals.
  ResidualModel& model(int axis, const std::array<std::int64_t, 3>& residuals) {
    const std::int64_t last = seen_ == 0 ? 0 : steps_[axis][(seen_ - 1) % kSteps];
    const int step_class = std::min(width(last), kStepClasses - 1);
    int cross = std::min(width(last_x_residual_), kCrossClasses[0] - 1);
    if (axis == 1) cross = std::min(width(residuals[0]), kCrossClasses[1] - 1);
    if (axis == 2) cross = std::min(width(residuals[0]) + width(residuals[1]), kCrossClasses[2] - 1);
    return models_[axis][static_cast<std::size_t>(step_class * kCrossClasses[axis] + cross)];
  }
  void record(const std::array<std::int64_t, 3>& step, std::int64_t x_residual) {
    last_x_residual_ = x_residual;
    const std::size_t last = seen_ % kRecent;
    for (int a = 0; a < 3; ++a) steps_[a][seen_ % kSteps] = step[a];
    ++seen_;
    for (int a = 0; a < 3; ++a) recent_[seen_ % kRecent][a] = recent_[last][a] + step[a];
  }

 private:
  static int width(std::int64_t v) { return std::bit_width(static_cast<std::uint64_t>(v < 0 ? -v : v)); }

  static constexpr std::size_t kSteps = 5;
  static constexpr std::size_t kRecent = 4;
  std::array<std::array<std::int64_t, kSteps>, 3> steps_{};  // per axis, the last at (seen_ - 1) % kSteps
  std::array<std::array<std::int64_t, 3>, kRecent> recent_{};  // cells, the last at seen_ % kRecent
  std::size_t seen_ = 0;
  std::int64_t last_x_residual_ = 0;
  std::array<std::vector<ResidualModel>, 3> models_{std::vector<ResidualModel>(kStepClasses * kCrossClasses[0]),
                                                    std::vector<ResidualModel>(kStepClasses * kCrossClasses[1]),
                                                    std::vector<ResidualModel>(kStepClasses * kCrossClasses[2])};
};

void encode_in_sequence(const std::vector<DirectCell>& cells, ByteWriter& w, KeptPoints& out) {
  const std::size_t n = cells.size();
  out.order.resize(n);
  std::iota(out.order.begin(), out.order.end(), 0u);
  for (int a = 0; a < 3; ++a) w.write_varint(cells[0][a]);
  RangeEncoder coder;
  SequenceModels models;
  models.start(cells[0]);
  for (std::size_t i = 1; i < n; ++i) {
    std::array<std::int64_t, 3> step{}, residual{};
    for (int a = 0; a < 3; ++a) {
      step[a] = static_cast<std::int64_t>(cells[i][a]) - static_cast<std::int64_t>(cells[i - 1][a]);
      residual[a] = step[a] - models.predicted(a, cells[i][0], cells[i][1]);
      models.model(a, residual).encode(coder, residual[a]);
    }
    models.record(step, residual[0]);
  }
  const std::vector<std::uint8_t> bytes = coder.finish();
  w.write_varint(bytes.size());
  w.write_bytes(bytes);
  out.cell_bytes = bytes.size();
  out.cells = n;
}

}  // namespace

KeptPoints encode_kept_points(const CodecParameters& params, const TileHeader& header, std::span<const double> xyz,
                              KeptOrder order) {
  const std::size_t n = xyz.size() / 3;
  if (n > kMaxDirectPointsPerTile)
    throw Error(ErrorCode::LimitExceeded, "kept points: " + std::to_string(n) + " points in one tile, over 2^24");
  KeptPoints out;
  ByteWriter w;
  w.write_varint(n);
  if (n == 0) {
    out.streams = w.take();
    return out;
  }
  w.write_varint(static_cast<std::uint64_t>(order));
  const DirectLattice lattice(header, params.direct_step);
  std::vector<DirectCell> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = lattice.cell_of(&xyz[3 * i]);
  if (order == KeptOrder::Lattice)
    encode_in_lattice_order(cells, w, out);
  else
    encode_in_sequence(cells, w, out);
  out.streams = w.take();
  return out;
}

namespace {

struct KeptWindow {
  std::size_t cells = 0;
  DirectWindow window;
};

struct KeptLayout {
  KeptHead head;
  std::vector<KeptWindow> windows;  // in lattice order
  DirectCell first{};               // in sequence
};

void read_windows(ByteReader& r, KeptLayout& l, const std::string& context) {
  const std::size_t count = r.read_count(l.head.points, "window count");
  if (count == 0) throw Error(ErrorCode::Corrupted, context + ": kept points: no window for the points");
  for (std::size_t k = 0; k < count; ++k) {
    KeptWindow kw;
    kw.cells = r.read_count(l.head.points - l.head.cells, "cell count");
    if (kw.cells == 0) throw Error(ErrorCode::Corrupted, context + ": kept points: a window of no cell");
    for (int a = 0; a < 3; ++a) kw.window.offset[a] = r.read_count(kMaxDirectCell, "window offset");
    kw.window.depth = static_cast<int>(r.read_count(kMaxDirectDepth, "window depth"));
    for (int a = 0; a < 3; ++a)
      if (kw.window.offset[a] + (std::uint64_t{1} << kw.window.depth) - 1 > kMaxDirectCell)
        throw Error(ErrorCode::Corrupted, context + ": kept points: window past the largest cell");
    l.head.cells += kw.cells;
    l.windows.push_back(kw);
  }
}

KeptLayout read_layout(ByteReader& r, const std::string& context, std::uint64_t max_stream) {
  KeptLayout l;
  l.head.points = r.read_count(kMaxDirectPointsPerTile, "point count");
  if (l.head.points == 0) return l;
  const std::uint64_t order = r.read_varint();
  if (order > static_cast<std::uint64_t>(KeptOrder::Sequence))
    throw Error(ErrorCode::Corrupted, context + ": kept points: unknown point order " + std::to_string(order));
  l.head.order = static_cast<KeptOrder>(order);
  if (l.head.order == KeptOrder::Lattice) {
    read_windows(r, l, context);
    l.head.cell_bytes = r.read_count(max_stream, "cells stream size");
    l.head.repeat_bytes = r.read_count(max_stream, "repeats stream size");
  } else {
    for (int a = 0; a < 3; ++a) l.first[a] = r.read_count(kMaxDirectCell, "first cell");
    l.head.cells = l.head.points;
    l.head.cell_bytes = r.read_count(max_stream, "sequence stream size");
  }
  return l;
}

std::vector<DirectCell> decode_in_lattice_order(const KeptLayout& layout, std::span<const std::uint8_t> cell_bytes,
                                                std::span<const std::uint8_t> repeat_bytes,
                                                const std::string& context) {
  const std::size_t n = layout.head.points;
  const bool repeated = layout.head.cells < n;
  if (repeated == repeat_bytes.empty())
    throw Error(ErrorCode::Corrupted, context + ": kept points: a repeats stream must be there exactly when cells repeat");
  RangeDecoder cell_decoder(cell_bytes, context + ": kept cells stream");
  RangeDecoder repeat_decoder(repeat_bytes, context + ": kept repeats stream");
  RepeatModels models;
  std::vector<DirectCell> out;
  out.reserve(n);
  for (const KeptWindow& kw : layout.windows) {
    for (const DirectCell& cell : decode_window_cells(cell_decoder, kw.cells, kw.window)) {
      const std::uint64_t copies = 1 + (repeated ? std::uint64_t{models.decode(repeat_decoder)} : 0);
      if (copies > n - out.size() || repeat_decoder.overrun())
        repeat_decoder.fail("more points than the tile's " + std::to_string(n));
      out.insert(out.end(), copies, cell);
    }
  }
  if (!cell_decoder.at_exact_end()) cell_decoder.fail("stream length does not match its content");
  if (out.size() != n)
    throw Error(ErrorCode::Corrupted, context + ": kept points: the cells hold " + std::to_string(out.size()) +
                                          " points, the tile says " + std::to_string(n));
  if (repeated && !repeat_decoder.at_exact_end()) repeat_decoder.fail("stream length does not match its content");
  return out;
}

std::vector<DirectCell> decode_in_sequence(const KeptLayout& layout, std::span<const std::uint8_t> bytes,
                                           const std::string& context) {
  const std::size_t n = layout.head.points;
  RangeDecoder decoder(bytes, context + ": kept sequence stream");
  SequenceModels models;
  models.start(layout.first);
  std::vector<DirectCell> out;
  out.reserve(n);
  out.push_back(layout.first);
  constexpr auto kLargest = static_cast<std::int64_t>(kMaxDirectCell);
  for (std::size_t i = 1; i < n; ++i) {
    if (i % 4096 == 0 && decoder.overrun()) decoder.fail("stream ends early");
    std::array<std::int64_t, 3> step{}, residual{};
    DirectCell cell{};
    for (int a = 0; a < 3; ++a) {
      residual[a] = models.model(a, residual).decode(decoder);
      // Every step and prediction lies within +-2^52: a residual past 2^54
      // cannot come from an encoder, and refusing it keeps the sums exact.
      if (residual[a] > 4 * kLargest || residual[a] < -4 * kLargest) decoder.fail("cell step out of range");
      step[a] = models.predicted(a, cell[0], cell[1]) + residual[a];
      const std::int64_t c = static_cast<std::int64_t>(out.back()[a]) + step[a];
      if (c < 0 || c > kLargest) decoder.fail("cell out of range at point " + std::to_string(i));
      cell[a] = static_cast<std::uint64_t>(c);
    }
    models.record(step, residual[0]);
    out.push_back(cell);
  }
  if (!decoder.at_exact_end()) decoder.fail("stream length does not match its content");
  return out;
}

}  // namespace

KeptHead kept_points_head(std::span<const std::uint8_t> streams, const std::string& context) {
  ByteReader r(streams, context + ": kept points");
  KeptHead head = read_layout(r, context, std::uint64_t{1} << 40).head;
  head.head_bytes = r.offset();
  return head;
}

DecodedKeptPoints decode_kept_points(std::span<const std::uint8_t> streams, const std::string& context) {
  ByteReader r(streams, context + ": kept points");
  const KeptLayout layout = read_layout(r, context, streams.size());
  if (layout.head.points == 0) {
    r.expect_end();
    return {};
  }
  const std::span<const std::uint8_t> cell_bytes = r.read_bytes(layout.head.cell_bytes);
  const std::span<const std::uint8_t> repeat_bytes = r.read_bytes(layout.head.repeat_bytes);
  r.expect_end();
  if (layout.head.order == KeptOrder::Sequence)
    return {KeptOrder::Sequence, decode_in_sequence(layout, cell_bytes, context)};
  return {KeptOrder::Lattice, decode_in_lattice_order(layout, cell_bytes, repeat_bytes, context)};
}

}  // namespace sspc::engine
