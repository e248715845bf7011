// Arbitrary bytes as one attribute stream of a fixed small cloud, decoded
// as a continuous attribute (without and with a reference attribute) and
// as a categorical one, in the spatial order and in sequence. The first byte of the
// input picks the point count (0 to 255 of the cloud's points), so short
// streams, empty tiles and the size checks are reached too.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/attributes/attribute_coder.hpp"
#include "error/error.hpp"

namespace {

// A reference attribute for scheme 3: a value per point of the helix.
const std::vector<double>& reference_values() {
  static const std::vector<double> values = [] {
    std::vector<double> v(255);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = 40 * std::sin(0.3 * static_cast<double>(i));
    return v;
  }();
  return values;
}

// A helix of 255 points: distinct positions, several predictors each.
std::vector<double> helix(std::size_t n) {
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    xyz.insert(xyz.end(), {std::cos(t), std::sin(t), 0.01 * t});
  }
  return xyz;
}

const std::vector<double>& cloud() {
  static const std::vector<double> xyz = helix(255);
  return xyz;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t n = data[0];
  const std::span<const double> xyz(cloud().data(), 3 * n);
  // The spatial order of the points and, for kept points in input order,
  // their own (CodingOrder::in_sequence): the two a stream is read in.
  const sspc::engine::CodingOrder spatial(xyz);
  const sspc::engine::CodingOrder sequence = sspc::engine::CodingOrder::in_sequence(n);
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  using sspc::engine::AttributeKind;
  const sspc::engine::AttributeReference reference{{AttributeKind::Continuous, 0.5},
                                                   std::span<const double>(reference_values().data(), n)};
  for (const int trial : {0, 1, 2, 3, 4}) {
    const AttributeKind kind = trial % 3 == 2 ? AttributeKind::Categorical : AttributeKind::Continuous;
    const sspc::engine::CodingOrder& order = trial < 3 ? spatial : sequence;
    try {
      const std::vector<double> values = sspc::engine::decode_attribute(
          {kind, 0.125}, order, stream, n, "fuzz attribute", trial % 3 == 1 ? reference : sspc::engine::AttributeReference{});
      if (values.size() != n) __builtin_trap();
    } catch (const sspc::Error&) {
    } catch (const std::logic_error&) {
      __builtin_trap();
    }
  }
  return 0;
}
