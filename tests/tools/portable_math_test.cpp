// The libm-free elementary functions against libm, over their whole use.
#include "tools/synth/portable_math.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using sspc::tools::portable_atan2;
using sspc::tools::portable_cos;
using sspc::tools::portable_log;
using sspc::tools::portable_sin;

TEST_CASE("portable sine and cosine agree with libm", "[synth][math]") {
  double worst = 0;
  for (double t = -3000.0; t < 3000.0; t += 0.0123)
    worst = std::max(
        {worst, std::abs(portable_sin(t) - std::sin(t)), std::abs(portable_cos(t) - std::cos(t))});
  CHECK(worst < 2e-9);
  CHECK(portable_sin(0.0) == 0.0);
  CHECK(portable_sin(0.5 * std::numbers::pi) == Approx(1.0).margin(1e-15));
}

TEST_CASE("portable logarithm agrees with libm", "[synth][math]") {
  double worst = 0;
  for (double u = 1e-300; u < 1e300; u *= 1.37)
    worst = std::max(
        worst, std::abs(portable_log(u) - std::log(u)) / std::max(1.0, std::abs(std::log(u))));
  for (double u = 0.001; u <= 1.0; u += 0.000917)
    worst = std::max(worst, std::abs(portable_log(u) - std::log(u)));
  CHECK(worst < 1e-14);
  CHECK(portable_log(1.0) == 0.0);
  CHECK(portable_log(0x1.0p-53) == Approx(-53 * std::numbers::ln2).epsilon(1e-15));
}

TEST_CASE("portable atan2 agrees with libm in every quadrant", "[synth][math]") {
  double worst = 0;
  for (int i = 0; i < 3600; ++i) {
    const double a = -std::numbers::pi + (i + 0.5) * 2 * std::numbers::pi / 3600;
    for (const double r : {1e-6, 0.3, 7.0}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(portable_atan2(y, x) - std::atan2(y, x)));
    }
  }
  CHECK(worst < 1e-11);
  CHECK(portable_atan2(0.0, 0.0) == 0.0);
  CHECK(portable_atan2(0.0, 1.0) == 0.0);
  CHECK(portable_atan2(1.0, 0.0) == Approx(0.5 * std::numbers::pi).margin(1e-15));
  CHECK(portable_atan2(0.0, -1.0) == Approx(std::numbers::pi).margin(1e-15));
}
