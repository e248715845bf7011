#pragma once
// Per-point attributes of a cloud TEST against those of a reference REF, for
// `sspc compare` and `sspc verify --reference`. Points are paired by nearest
// neighbour both ways (engine/attributes/attribute_transfer.hpp, with TEST as
// the decoded cloud and REF as the input):
//   ref->test: each REF point against its nearest TEST point,
//   test->ref: each TEST point against its nearest REF point.
// Each attribute has one headline measure:
//   - categorical: agreement, the share of points whose value equals that of
//     their nearest point in the other cloud, the smaller of both ways;
//   - gps_time: RMS in seconds, from the larger mean square error;
//   - any other continuous attribute: PSNR 10 log10(peak^2 / MSE) from the
//     larger MSE, the peak being the largest REF value (for red, green and
//     blue the colour peak below). When that largest value is not positive a
//     PSNR says nothing, and the RMS is given instead.
// With red, green and blue in both files, colour is also measured as the
// BT.709 luma Y = 0.2126 R + 0.7152 G + 0.0722 B, peak 255 when every REF
// channel value is at most 255, else 65535.
//
// Beside each achieved value stands its ceiling: the same measure when every
// TEST point holds the exact value of its nearest REF point, which is what
// TEST's geometry allows nearest-neighbour transfer to reach. A blending
// transfer can beat it on a continuous attribute; never on a categorical one.
#include <optional>
#include <string>
#include <vector>

#include "engine/attributes/attribute_transfer.hpp"
#include "io/point_block.hpp"
#include "tools/json_writer.hpp"

namespace sspc::tools {

enum class AttributeMeasure { Psnr, Agreement, Rms };
enum class AttributePresence { Both, RefOnly, TestOnly };

struct AttributeComparison {
  std::string name;  // canonical name; "colour" for the luma
  io::AttributeKind kind = io::AttributeKind::Continuous;
  AttributePresence presence = AttributePresence::Both;
  AttributeMeasure measure = AttributeMeasure::Psnr;
  double peak = 0;                 // PSNR only
  engine::TransferError achieved;  // TEST's values against REF's
  engine::TransferError ceiling;   // TEST holding its nearest REF values

  // The headline: PSNR in dB (infinite when equal), agreement in [0, 1], or
  // RMS in the attribute's unit. Only meaningful when presence is Both.
  double value() const { return headline(achieved); }
  double ceiling_value() const { return headline(ceiling); }
  // How far the achieved value stays from the ceiling, positive when below
  // it (PSNR and agreement lower, RMS higher); 0 when they are equal.
  double gap() const;
  // The achieved measure one way only.
  double ref_to_test() const;
  double test_to_ref() const;

 private:
  double headline(const engine::TransferError& e) const;
  double one_way(double mse, double agreement) const;
};

struct AttributeReport {
  // REF's attributes in its order, then those only TEST has.
  std::vector<AttributeComparison> attributes;
  // The luma, when both files have red, green and blue.
  std::optional<AttributeComparison> colour;

  bool empty() const { return attributes.empty() && !colour; }
};

// Measures every attribute the two blocks share (by canonical name) and
// lists the others. The nearest-neighbour maps are built once, and only when
// an attribute is shared. Throws InvalidArgument when TEST has points and
// REF none while an attribute is shared.
AttributeReport compare_attributes(const io::PointBlock& ref, const io::PointBlock& test);

// One JSON object per attribute: "name", "kind" ("continuous" or
// "categorical"), then either "only_in" ("ref" or "test") or the measure's
// keys: "psnr" (dB, null when infinite, with its "peak"), "agreement" (a
// share in [0, 1]) or "rms" (the attribute's unit), each with "_ceiling",
// "_ref_to_test" and "_test_to_ref" variants, and "gap" (see gap()).
// colour_json gives the luma's object, with the PSNR keys.
std::vector<JsonObjectWriter> attributes_json(const AttributeReport& report);
JsonObjectWriter colour_json(const AttributeComparison& colour);

// The table of `report` on stdout; prints nothing when it is empty.
void print_attribute_table(const AttributeReport& report);

}  // namespace sspc::tools
