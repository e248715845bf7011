// CoefficientQuantizer: level = floor(|c| / step + 1/2 - z) with the sign of
// c, so with dead zone z the reconstruction error lies in
// (-(1/2 + z) step, (1/2 - z) step] toward zero, coefficients below
// (1/2 + z) step vanish, and z = 0 is plain rounding (error <= step / 2).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine/codec/coefficient_quantizer.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::engine::CoefficientQuantizer;
using sspc::engine::QuantizedCode;
using sspc::engine::SparseCode;
using sspc::test::CloudRng;

SparseCode random_code(CloudRng& rng, double scale) {
  SparseCode code;
  std::vector<bool> used(64, false);
  const int n = 1 + static_cast<int>(rng.below(12));
  while (static_cast<int>(code.atoms.size()) < n) {
    const auto a = static_cast<std::uint16_t>(rng.below(64));
    if (used[a]) continue;
    used[a] = true;
    code.atoms.push_back(a);  // selection order, not sorted
    code.values.push_back(rng.uniform(-scale, scale));
  }
  return code;
}

double value_of(const SparseCode& code, std::uint16_t atom) {
  for (std::size_t k = 0; k < code.atoms.size(); ++k)
    if (code.atoms[k] == atom) return code.values[k];
  return 0;
}

}  // namespace

TEST_CASE("quantization error stays within the dead-zone interval", "[codec][quantizer]") {
  CloudRng rng(91);
  for (double z : {0.0, 0.1, 0.2, 0.45}) {
    const double step = 0.37;
    const CoefficientQuantizer q(step, z);
    std::size_t kept = 0, dropped = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const SparseCode code = random_code(rng, 6 * step);
      const QuantizedCode qc = q.quantize(code);
      REQUIRE(qc.atoms.size() == qc.levels.size());
      REQUIRE(std::is_sorted(qc.atoms.begin(), qc.atoms.end()));
      REQUIRE(std::adjacent_find(qc.atoms.begin(), qc.atoms.end()) == qc.atoms.end());
      const SparseCode back = q.dequantize(qc);
      REQUIRE(back.atoms == qc.atoms);
      for (std::size_t k = 0; k < qc.levels.size(); ++k) {
        REQUIRE(qc.levels[k] != 0);
        REQUIRE(back.values[k] == qc.levels[k] * step);
      }
      for (std::size_t k = 0; k < code.atoms.size(); ++k) {
        const double c = code.values[k];
        const double r = value_of(back, code.atoms[k]);
        INFO("c = " << c << ", dead zone " << z);
        if (r == 0) {
          ++dropped;
          REQUIRE(std::abs(c) < (0.5 + z) * step * (1 + 1e-12));
        } else {
          ++kept;
          REQUIRE(std::signbit(r) == std::signbit(c));
          // Shrunk toward zero by up to (1/2 + z) steps, grown by up to (1/2 - z).
          const double toward_zero = std::abs(c) - std::abs(r);
          REQUIRE(toward_zero < (0.5 + z) * step * (1 + 1e-12));
          REQUIRE(toward_zero >= -(0.5 - z) * step * (1 + 1e-12));
        }
        if (z == 0) REQUIRE(std::abs(c - r) <= 0.5 * step * (1 + 1e-12));
      }
    }
    CHECK(kept > 1000);
    CHECK(dropped > 100);
  }
}

TEST_CASE("the dead zone threshold is (1/2 + z) steps", "[codec][quantizer]") {
  const double step = 0.25, z = 0.2;
  const CoefficientQuantizer q(step, z);
  const double threshold = (0.5 + z) * step;
  SparseCode code;
  code.atoms = {9, 3, 5, 7};
  code.values = {threshold * 0.999, -threshold * 0.999, threshold * 1.001, -threshold * 1.001};
  const QuantizedCode qc = q.quantize(code);
  CHECK(qc.atoms == std::vector<std::uint16_t>{5, 7});
  CHECK(qc.levels == std::vector<std::int32_t>{1, -1});
  // Level n starts at (n - 1/2 + z) steps.
  code.atoms = {0, 1};
  code.values = {(2.5 + z) * step * 0.999, (2.5 + z) * step * 1.001};
  CHECK(q.quantize(code).levels == std::vector<std::int32_t>{2, 3});
}

TEST_CASE("empty and all-small codes quantize to nothing", "[codec][quantizer]") {
  const CoefficientQuantizer q(1.0, 0.2);
  CHECK(q.quantize(SparseCode{}).atoms.empty());
  SparseCode small;
  small.atoms = {1, 2};
  small.values = {0.69, -0.3};
  const QuantizedCode qc = q.quantize(small);
  CHECK(qc.atoms.empty());
  CHECK(qc.levels.empty());
  CHECK(q.dequantize(qc).values.empty());
}
