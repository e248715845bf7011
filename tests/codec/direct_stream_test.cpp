// The direct part of a payload head in every form, and a split stream:
// cells near the sensor, sweeps beyond, in one range-coded stream.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/codec/cell_sequence.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/direct_stream.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/lattice_point_coder.hpp"
#include "error/error.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::ByteReader;
using sspc::engine::ByteWriter;
using sspc::engine::CodecParameters;
using sspc::engine::DirectForm;
using sspc::engine::DirectHead;

CodecParameters parameters(bool sweeps) {
  CodecParameters p = sspc::test::test_parameters();
  p.tile_radius_scales = true;
  p.direct_sweeps = sweeps;
  return p;
}

DirectHead round_trip(const DirectHead& head, const CodecParameters& p) {
  ByteWriter w;
  sspc::engine::write_direct_head(w, head, p);
  const std::vector<std::uint8_t> bytes = w.take();
  ByteReader r(bytes, "test head");
  const DirectHead back = sspc::engine::read_direct_head(r, p);
  r.expect_end();
  return back;
}

ErrorCode head_error(const std::vector<std::uint64_t>& varints, const CodecParameters& p) {
  ByteWriter w;
  for (const std::uint64_t v : varints) w.write_varint(v);
  const std::vector<std::uint8_t> bytes = w.take();
  return sspc::test::code_of([&] {
    ByteReader r(bytes, "test head");
    sspc::engine::read_direct_head(r, p);
  });
}

}  // namespace

TEST_CASE("the direct head round-trips in every form", "[codec][direct_stream]") {
  const CodecParameters v5 = parameters(true);
  const DirectHead cells{9, DirectForm::Cells, 9, {{100, 200, 300}, 5}};
  const DirectHead sweeps{70, DirectForm::Sweeps, 0, {}};
  const DirectHead split{70, DirectForm::Split, 20, {{1, 2, 3}, 7}};
  const DirectHead tilted_sweeps{70, DirectForm::TiltedSweeps, 0, {}};
  const DirectHead tilted_split{70, DirectForm::TiltedSplit, 20, {{1, 2, 3}, 7}};
  const DirectHead sequence{90, DirectForm::Sequence, 90, {{4, 5, 6}, 8}};
  for (const DirectHead& h : {cells, sweeps, split, tilted_sweeps, tilted_split, sequence}) {
    INFO(sspc::engine::direct_form_name(h.form));
    const DirectHead back = round_trip(h, v5);
    CHECK(back.count == h.count);
    CHECK(back.form == h.form);
    CHECK(back.cells == h.cells);
    CHECK(back.swept() == h.swept());
    CHECK(back.window.offset == h.window.offset);
    CHECK(back.window.depth == h.window.depth);
  }
  // Before version 5 the head has no form: cells only, and none may be written otherwise.
  const CodecParameters v4 = parameters(false);
  CHECK(round_trip(cells, v4).window.depth == 5);
  ByteWriter w;
  for (const std::uint64_t v : {9, 100, 200, 300, 5}) w.write_varint(v);
  ByteWriter mine;
  sspc::engine::write_direct_head(mine, cells, v4);
  CHECK(mine.take() == w.take());
  ByteWriter refused;
  CHECK_THROWS_AS(sspc::engine::write_direct_head(refused, sweeps, v4), sspc::Error);
}

TEST_CASE("a direct head with an unknown form or an impossible split is refused", "[codec][direct_stream]") {
  const CodecParameters v5 = parameters(true);
  CHECK(head_error({5, 6}, v5) == ErrorCode::LimitExceeded);     // no form 6
  CHECK(head_error({5, 2, 0}, v5) == ErrorCode::Corrupted);      // a split without cells
  CHECK(head_error({5, 4, 0}, v5) == ErrorCode::Corrupted);      // a tilted split without cells
  CHECK(head_error({5, 2, 5}, v5) == ErrorCode::LimitExceeded);  // a split without sweeps
  CHECK(head_error({5, 4, 5}, v5) == ErrorCode::LimitExceeded);
  CHECK(head_error({5, 2}, v5) == ErrorCode::Truncated);
  CHECK(head_error({(std::uint64_t{1} << 24) + 1}, v5) == ErrorCode::LimitExceeded);
}

TEST_CASE("a split stream decodes its cells, then its sweeps", "[codec][direct_stream]") {
  CodecParameters p = parameters(true);
  p.direct_error = 0.02;
  p.direct_step = sspc::engine::direct_step_for(p.direct_error);
  sspc::test::CloudRng rng(21);
  const std::vector<sspc::engine::DirectCell> cells = sspc::test::random_direct_cells(300, 1000, 64, rng);
  const sspc::engine::DirectWindow window = sspc::engine::window_of(cells);
  const std::vector<double> scan = sspc::test::ring_scan(8, 400, 0.01, 22);

  sspc::engine::RangeEncoder enc;
  std::vector<sspc::engine::LatticeCell> local;
  for (const auto& c : cells)
    local.push_back({static_cast<std::uint32_t>(c[0] - window.offset[0]), static_cast<std::uint32_t>(c[1] - window.offset[1]),
                     static_cast<std::uint32_t>(c[2] - window.offset[2])});
  sspc::engine::encode_lattice_points(enc, local, window.depth);
  const std::size_t swept = sspc::engine::encode_sensor_sweep(enc, scan, {}, p.direct_step, {p.direct_error}).count;
  REQUIRE(swept > 0);
  const std::vector<std::uint8_t> bytes = enc.finish();

  const DirectHead head{cells.size() + swept, DirectForm::Split, cells.size(), window, 0};
  sspc::engine::RangeDecoder dec(bytes, "test split");
  const sspc::engine::DecodedDirect out = sspc::engine::decode_direct_stream(dec, head, p);
  CHECK(dec.at_exact_end());
  CHECK(out.cells == cells);
  CHECK(out.swept.size() == 3 * swept);
  CHECK(sspc::test::farthest_from(scan, out.swept) <= p.direct_error);
}

TEST_CASE("the canonical order is the cells sorted by window code, each once", "[codec][direct_stream]") {
  // Cells of a window offset from zero (the order within it is not the
  // cells' own Morton order), many of them twice or more.
  sspc::test::CloudRng rng(11);
  std::vector<sspc::engine::DirectCell> cells;
  for (int i = 0; i < 5000; ++i) {
    const sspc::engine::DirectCell c{1000 + rng.below(300), 77 + rng.below(40), 5 + rng.below(900)};
    for (std::uint64_t copies = 1 + rng.below(3); copies > 0; --copies) cells.push_back(c);
  }
  const sspc::engine::DirectWindow window = sspc::engine::window_of(cells);
  std::vector<sspc::engine::DirectCell> expected = cells;
  std::sort(expected.begin(), expected.end(), [&](const auto& a, const auto& b) {
    return sspc::engine::window_code(a, window) < sspc::engine::window_code(b, window);
  });
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  sspc::engine::canonical_order(cells, window);
  CHECK(cells == expected);
}

namespace {

// A range scan's cells in its own order: rows across a curved surface,
// each cell a steady but not whole step on from the one before (a
// scanner's angular step), each row a little further than the last.
std::vector<sspc::engine::DirectCell> scan_rows(int rows, int columns) {
  std::vector<sspc::engine::DirectCell> cells;
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < columns; ++k) {
      const double x = 1000 + 1.37 * k + 0.05 * r;
      const double y = 2000 + 1.7 * r + 0.3 * std::sin(0.1 * k);
      const double z = 500 + 0.004 * (k - 60) * (k - 60) + 0.8 * r + 0.6 * std::sin(0.3 * k);
      cells.push_back({static_cast<std::uint64_t>(x), static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(z)});
    }
  return cells;
}

struct Coded {
  DirectHead head;
  std::vector<std::uint8_t> bytes;
};

Coded code_direct(const std::vector<sspc::engine::DirectCell>& canonical,
                  const std::vector<sspc::engine::DirectCell>& in_order, const CodecParameters& p) {
  sspc::engine::RangeEncoder enc;
  sspc::engine::DirectPoints points;
  points.cells = canonical;
  points.in_input_order = in_order;
  points.input_points = canonical.size();
  Coded c;
  c.head = sspc::engine::encode_direct_stream(enc, points, p);
  c.bytes = enc.finish();
  return c;
}

}  // namespace

TEST_CASE("cells in a scanner's order go in that order as form 5 and decode in it", "[codec][direct_stream]") {
  const CodecParameters p = parameters(true);
  const std::vector<sspc::engine::DirectCell> in_order = scan_rows(40, 120);
  std::vector<sspc::engine::DirectCell> canonical = in_order;
  const sspc::engine::DirectWindow window = sspc::engine::window_of(canonical);
  sspc::engine::canonical_order(canonical, window);
  REQUIRE(canonical.size() == in_order.size());

  const Coded lattice = code_direct(canonical, {}, p);
  const Coded sequence = code_direct(canonical, in_order, p);
  CHECK(lattice.head.form == DirectForm::Cells);
  REQUIRE(sequence.head.form == DirectForm::Sequence);
  CHECK(10 * sequence.bytes.size() < 9 * lattice.bytes.size());
  CHECK(sequence.head.window.offset == window.offset);
  CHECK(sequence.head.window.depth == window.depth);

  sspc::engine::RangeDecoder dec(sequence.bytes, "test sequence");
  const sspc::engine::DecodedDirect out = sspc::engine::decode_direct_stream(dec, sequence.head, p);
  CHECK(dec.at_exact_end());
  CHECK(out.cells == in_order);
  CHECK(out.swept.empty());

  // Shuffled, the order carries nothing: the lattice's tree is smaller.
  std::vector<sspc::engine::DirectCell> shuffled = in_order;
  sspc::test::CloudRng rng(5);
  for (std::size_t i = shuffled.size() - 1; i > 0; --i) std::swap(shuffled[i], shuffled[rng.below(i + 1)]);
  const Coded scattered = code_direct(canonical, shuffled, p);
  CHECK(scattered.head.form == DirectForm::Cells);
  CHECK(scattered.bytes == lattice.bytes);
  // Before version 5 there is no form to name it by.
  CHECK(code_direct(canonical, in_order, parameters(false)).head.form == DirectForm::Cells);
}

TEST_CASE("a form 5 stream whose cells leave their window is refused", "[codec][direct_stream]") {
  const CodecParameters p = parameters(true);
  const std::vector<sspc::engine::DirectCell> in_order = scan_rows(20, 100);
  std::vector<sspc::engine::DirectCell> canonical = in_order;
  sspc::engine::canonical_order(canonical, sspc::engine::window_of(canonical));
  const Coded sequence = code_direct(canonical, in_order, p);
  REQUIRE(sequence.head.form == DirectForm::Sequence);
  // The same bytes read against a window one level shallower: the first
  // cell's bits shift, and the cells walk out of it.
  DirectHead narrow = sequence.head;
  narrow.window.depth -= 1;
  CHECK(sspc::test::code_of([&] {
          sspc::engine::RangeDecoder dec(sequence.bytes, "test sequence");
          sspc::engine::decode_direct_stream(dec, narrow, p);
        }) == ErrorCode::Corrupted);
  // Cut short, it says so.
  const std::vector<std::uint8_t> cut(sequence.bytes.begin(), sequence.bytes.begin() + sequence.bytes.size() / 3);
  CHECK(sspc::test::code_of([&] {
          sspc::engine::RangeDecoder dec(cut, "test sequence");
          sspc::engine::decode_direct_stream(dec, sequence.head, p);
          if (!dec.at_exact_end()) dec.fail("stream length does not match its content");
        }) == ErrorCode::Corrupted);
}

TEST_CASE("cells in order: each distinct cell once, where its first point lies", "[codec][direct_stream]") {
  using sspc::engine::DirectCell;
  // Six points, two of them in cells met before.
  const std::vector<DirectCell> cells = {{5, 5, 5}, {4, 4, 5}, {6, 5, 5}, {5, 5, 5}, {7, 6, 5}, {4, 4, 5}};
  // The places: the second point came first, the fourth last.
  const std::vector<std::uint32_t> places = {1, 0, 2, 9, 3, 4};
  std::vector<DirectCell> canonical = cells;
  const sspc::engine::DirectWindow window = sspc::engine::window_of(canonical);
  sspc::engine::canonical_order(canonical, window);
  const std::vector<DirectCell> expected = {{4, 4, 5}, {5, 5, 5}, {6, 5, 5}, {7, 6, 5}};
  CHECK(sspc::engine::cells_in_order(cells, places, canonical, window) == expected);
  // Places that repeat say nothing of an order.
  const std::vector<std::uint32_t> repeated = {1, 0, 2, 9, 3, 3};
  CHECK(sspc::engine::cells_in_order(cells, repeated, canonical, window).empty());
}

TEST_CASE("a sequence trial stops once past its budget", "[codec][direct_stream]") {
  const std::vector<sspc::engine::DirectCell> cells = scan_rows(40, 120);
  sspc::engine::RangeEncoder whole;
  REQUIRE(sspc::engine::encode_cell_steps(whole, cells, sspc::engine::ZPrediction::Adaptive));
  const std::size_t size = whole.finish().size();
  sspc::engine::RangeEncoder cut;
  CHECK_FALSE(sspc::engine::encode_cell_steps(cut, cells, sspc::engine::ZPrediction::Adaptive, size / 2));
  CHECK(cut.emitted_bytes() < size);
  sspc::engine::RangeEncoder enough;
  CHECK(sspc::engine::encode_cell_steps(enough, cells, sspc::engine::ZPrediction::Adaptive, size));
}
