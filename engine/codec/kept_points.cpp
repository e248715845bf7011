#include "engine/codec/kept_points.hpp"

#include <algorithm>
#include <array>
#include <numeric>

#include "engine/codec/cell_sequence.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

// The payload's order field: lattice, or a sequence and how its z steps are
// predicted (1, before the adaptive prediction, reads as it was written).
enum class OrderField : std::uint64_t { Lattice = 0, NearestSequence = 1, AdaptiveSequence = 2 };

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

void encode_in_sequence(const std::vector<DirectCell>& cells, ByteWriter& w, KeptPoints& out) {
  const std::size_t n = cells.size();
  out.order.resize(n);
  std::iota(out.order.begin(), out.order.end(), 0u);
  for (int a = 0; a < 3; ++a) w.write_varint(cells[0][a]);
  RangeEncoder coder;
  encode_cell_steps(coder, cells, ZPrediction::Adaptive);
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
  w.write_varint(static_cast<std::uint64_t>(order == KeptOrder::Lattice ? OrderField::Lattice
                                                                        : OrderField::AdaptiveSequence));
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
  ZPrediction z = ZPrediction::Adaptive;  // in sequence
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
  if (order > static_cast<std::uint64_t>(OrderField::AdaptiveSequence))
    throw Error(ErrorCode::Corrupted, context + ": kept points: unknown point order " + std::to_string(order));
  l.head.order = order == static_cast<std::uint64_t>(OrderField::Lattice) ? KeptOrder::Lattice : KeptOrder::Sequence;
  l.z = order == static_cast<std::uint64_t>(OrderField::NearestSequence) ? ZPrediction::Nearest : ZPrediction::Adaptive;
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
  std::vector<DirectCell> out = decode_cell_steps(decoder, layout.first, n, kMaxDirectCell, layout.z);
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
