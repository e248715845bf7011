#pragma once
// The direct stream of a tile payload and what its head says of it: the
// points no patch represents, as cells of the direct lattice
// (direct_lattice.hpp, through the lattice point coder), as a spinning
// sensor's sweeps (sensor_sweep.hpp), or (format version 5) the ones near
// the sensor as cells and the far rings as sweeps. The encoder keeps the
// smallest; docs/format.md pins the layout.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/range_coder.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// A spinning sensor's frame in its own coordinates has the sensor at the
// origin: where sweeps are tried around in the tile that holds it, besides
// wherever the tile's points place a sensor (sensor_locator.hpp).
inline constexpr std::array<double, 3> kSensorOrigin = {0, 0, 0};

// Forms 3 and 4 are 1 and 2 around a tilted sensor: the sweep body carries
// the tilt. Form 5 codes the cells of form 0 in the input's order, each from
// the one before (cell_sequence.hpp): a scanner's order, which a range scan
// keeps, puts the next cell a steady step on. A reader from before a form
// refuses it.
enum class DirectForm : std::uint8_t {
  Cells = 0,
  Sweeps = 1,
  Split = 2,
  TiltedSweeps = 3,
  TiltedSplit = 4,
  Sequence = 5
};
const char* direct_form_name(DirectForm form);
inline bool is_split(DirectForm f) { return f == DirectForm::Split || f == DirectForm::TiltedSplit; }
inline bool is_tilted(DirectForm f) { return f == DirectForm::TiltedSweeps || f == DirectForm::TiltedSplit; }
inline bool is_swept_only(DirectForm f) { return f == DirectForm::Sweeps || f == DirectForm::TiltedSweeps; }

// Fewer cells than this are not tried in the input's order (form 5): the
// lattice coder's tree holds them in a few bytes either way.
inline constexpr std::size_t kMinSequenceCells = 64;

// The direct part of a payload head.
struct DirectHead {
  std::size_t count = 0;  // cells and swept points together
  DirectForm form = DirectForm::Cells;
  std::size_t cells = 0;  // of `count`, lattice cells; the rest are swept points
  DirectWindow window;    // of the cells
  // Input points the stream stands for beyond `count`, which the decoder
  // adds among them (CodecParameters::direct_point_fill; 0 otherwise).
  std::size_t filled = 0;
  std::size_t swept() const { return count - cells; }
};

// Before version 5 (no sweeps in the parameters) the head has no form field.
void write_direct_head(ByteWriter& w, const DirectHead& head, const CodecParameters& params);
// Throws Corrupted / LimitExceeded naming the reader's context and the field.
DirectHead read_direct_head(ByteReader& r, const CodecParameters& params);

// What the encoder may code: the tile's direct cells (canonical order) and,
// for a sweep, the points themselves with the cell of each.
struct DirectPoints {
  std::span<const DirectCell> cells;
  // The same cells in the input's order (empty: not tried as form 5).
  std::span<const DirectCell> in_input_order;
  std::span<const double> xyz;
  std::span<const DirectCell> point_cells;
  std::size_t input_points = 0;  // the tile's input points these stand for
  std::span<const SensorPose> sensors;  // where sweeps are tried around, each in turn
};

// Codes the smallest form the parameters allow into `enc` and returns its
// head. The cells must fit one window of at most kMaxDirectDepth levels.
// run: how the trials run, at once or in turn (the bytes are the same).
DirectHead encode_direct_stream(RangeEncoder& enc, const DirectPoints& points, const CodecParameters& params,
                                const PieceRunner& run = {});

struct DecodedDirect {
  std::vector<DirectCell> cells;  // ascending Morton order of the window; form 5: the coded order
  std::vector<double> swept;      // x, y, z, in coded order
};
DecodedDirect decode_direct_stream(RangeDecoder& dec, const DirectHead& head, const CodecParameters& params);

}  // namespace sspc::engine
