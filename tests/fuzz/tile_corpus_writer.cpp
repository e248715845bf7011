// Writes the seed corpus of the tile-decoder fuzz target into a directory:
// payloads for the harness's fixed container, each a different shape of
// tile. Rerun it when the tile format changes:
//   build/tests/codec/tile_corpus_writer tests/fuzz/corpus/tile_decoder
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/codec/cell_sequence.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "tests/fuzz/tile_decoder_harness.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::TileContent;

sspc::engine::TileHeader sheet_header() {
  const sspc::fuzz::Container& c = sspc::fuzz::container();
  return sspc::engine::read_tile_header(c.payload, sspc::engine::tile_header_layout(c.params), "sheet");
}

// The streams of `content` behind `header` (the sheet's own by default).
std::vector<std::uint8_t> payload_of(const TileContent& content, const sspc::engine::TileHeader& header = sheet_header(),
                                     bool seed_cells_by_lattice = false) {
  sspc::engine::CodecParameters params = sspc::fuzz::container().params;
  params.seed_cells_by_lattice = seed_cells_by_lattice;
  sspc::engine::ByteWriter w;
  sspc::engine::write_tile_header(w, header, sspc::engine::tile_header_layout(params));
  w.write_bytes(sspc::engine::encode_tile_streams(content, params).payload);
  return w.take();
}

// The sheet's header with its lattice measured from far enough below a
// sensor frame for every cell to be counted from it.
sspc::engine::TileHeader frame_header(double reach) {
  sspc::engine::TileHeader h = sheet_header();
  h.origin = {-reach, -reach, -reach};
  return h;
}

// Farther than any point of a scaled ring scan from its sensor.
constexpr double kFrameReach = 1e4;

// A spinning sensor's frame as the direct points of a tile, scaled so the
// direct error is `error` of it: the payload codes them as sweeps (or, for
// dense near rings, partly as cells).
// `sensor`: where the frame's sensor stands and leans (the ring scan is
// carried there), and where the sweeps are tried around.
TileContent swept_content(int lasers, int columns, double noise, std::uint64_t seed, double error,
                          const sspc::engine::SensorPose& sensor = {}) {
  const sspc::fuzz::Container& c = sspc::fuzz::container();
  TileContent content;
  content.direct_xyz = sspc::test::ring_scan(lasers, columns, noise, seed);
  for (double& v : content.direct_xyz) v *= c.params.direct_error / error;
  const sspc::engine::SweepFrame frame(sensor);
  for (std::size_t i = 0; i < content.direct_xyz.size(); i += 3) {
    double* p = &content.direct_xyz[i];
    frame.to_world(p, p);
    for (int a = 0; a < 3; ++a) p[a] += sensor.origin[static_cast<std::size_t>(a)];
  }
  content.sensors = {sensor};
  const sspc::engine::DirectLattice lattice(frame_header(kFrameReach), c.params.direct_step);
  for (std::size_t i = 0; i < content.direct_xyz.size(); i += 3)
    content.direct_point_cells.push_back(lattice.cell_of(&content.direct_xyz[i]));
  content.direct = content.direct_point_cells;
  sspc::engine::canonical_order(content.direct, sspc::engine::window_of(content.direct));
  return content;
}

// A range scan's rows about the middle of `header`'s region, in their
// order, as the tile's direct cells: the payload codes them in that order
// (direct form 5).
TileContent scanned_content(const sspc::engine::TileHeader& header) {
  const sspc::fuzz::Container& c = sspc::fuzz::container();
  const sspc::engine::DirectLattice lattice(header, c.params.direct_step);
  std::vector<sspc::engine::DirectCell> cells;
  std::vector<std::uint32_t> places;
  // In steps of the lattice: a steady but not whole step along each row,
  // over a curved surface.
  const double s = c.params.direct_step;
  for (int row = 0; row < 40; ++row)
    for (int k = 0; k < 120; ++k) {
      double p[3];
      for (int a = 0; a < 3; ++a) p[a] = 0.5 * (header.region_min[a] + header.region_max[a]);
      p[0] += s * (1.37 * (k - 60) + 0.05 * row);
      p[1] += s * (1.7 * (row - 20) + 0.3 * std::sin(0.1 * k));
      p[2] += s * (0.004 * (k - 60) * (k - 60) + 0.8 * (row - 20) + 0.6 * std::sin(0.3 * k));
      cells.push_back(lattice.cell_of(p));
      places.push_back(static_cast<std::uint32_t>(places.size()));
    }
  TileContent content;
  content.direct = cells;
  const sspc::engine::DirectWindow window = sspc::engine::window_of(content.direct);
  sspc::engine::canonical_order(content.direct, window);
  content.direct_in_input_order = sspc::engine::cells_in_order(cells, places, content.direct, window);
  return content;
}

// A tile's payload with its region emptied along x.
std::vector<std::uint8_t> with_empty_region(std::vector<std::uint8_t> payload) {
  constexpr std::size_t kRegionMinX = 24, kRegionMaxX = 48;
  std::copy_n(payload.begin() + kRegionMinX, 8, payload.begin() + kRegionMaxX);
  return payload;
}

void write(const std::filesystem::path& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                   static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tile_corpus_writer DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const sspc::fuzz::Container& c = sspc::fuzz::container();
  const TileContent sheet = sspc::engine::decode_tile_streams(
      sspc::engine::tile_streams_part(c.payload, sspc::engine::tile_header_layout(c.params), "sheet"), c.params, "sheet");
  write(dir, "valid-sheet.tile", c.payload);
  write(dir, "valid-empty.tile", payload_of({}));
  write(dir, "valid-one-seed.tile", payload_of(TileContent::of({sheet.records.front()})));
  write(dir, "valid-direct-only.tile", payload_of(TileContent::of({}, sheet.direct)));
  TileContent partial;
  for (const auto& r : sheet.records)
    if (!r.support.full()) partial.records.push_back(r);
  write(dir, "valid-partial-supports.tile", payload_of(partial));
  // The sheet's seeds as parameters "SPP7" code them (the harness reads a
  // payload both ways; this one is valid only that way).
  write(dir, "lattice-valid-sheet.tile", payload_of(sheet, sheet_header(), true));
  const TileContent swept = swept_content(8, 400, 0.01, 1, 0.0223);
  const TileContent split = swept_content(64, 1000, 0.02, 3, 0.1);
  const auto swept_tile = sspc::engine::encode_tile_streams(swept, c.params);
  const auto split_tile = sspc::engine::encode_tile_streams(split, c.params);
  // A sensor away from the origin and leaning: direct form 3.
  const TileContent tilted = swept_content(8, 400, 0.01, 2, 0.0223, {{3.5, -2.25, 1.0}, {0.02, -0.01}});
  const auto tilted_tile = sspc::engine::encode_tile_streams(tilted, c.params);
  const sspc::engine::TileHeader frame = frame_header(kFrameReach);
  if (swept_tile.swept_points != swept_tile.direct_points || split_tile.swept_points == 0 ||
      split_tile.swept_points == split_tile.direct_points || tilted_tile.swept_points != tilted_tile.direct_points) {
    std::fprintf(stderr, "tile_corpus_writer: the sensor's frames did not go as sweeps and as a split (%zu of %zu, %zu of %zu swept)\n", swept_tile.swept_points, swept_tile.direct_points, split_tile.swept_points, split_tile.direct_points);
    return 1;
  }
  // The sheet is a few dozen lattice steps across: the scan's region is wider.
  sspc::engine::TileHeader wide = frame;
  for (int a = 0; a < 3; ++a) {
    wide.region_min[a] = -kFrameReach / 2;
    wide.region_max[a] = kFrameReach / 2;
  }
  const TileContent scanned = scanned_content(wide);
  if (!sspc::engine::encode_tile_streams(scanned, c.params).direct_in_input_order) {
    std::fprintf(stderr, "tile_corpus_writer: the scanned rows did not go in their order\n");
    return 1;
  }
  write(dir, "valid-direct-in-order.tile", payload_of(scanned, wide));
  write(dir, "valid-swept.tile", payload_of(swept, frame));
  write(dir, "valid-split.tile", payload_of(split, frame));
  write(dir, "valid-tilted-swept.tile", payload_of(tilted, frame));
  write(dir, "invalid-direct-in-empty-region.tile", with_empty_region(payload_of(TileContent::of({}, sheet.direct))));
  std::vector<std::uint8_t> cut(c.payload.begin(), c.payload.end() - 7);
  write(dir, "invalid-truncated.tile", cut);
  std::printf("%zu seeds (%zu with partial supports), %zu direct points\n", sheet.records.size(),
              partial.records.size(), sheet.direct.size());
  return 0;
}
