#pragma once
// Elementary functions from +, -, *, / and sqrt alone. The synthetic scenes
// evaluate them for every sample; libm's versions may differ in the last bit
// between library builds and CPUs (glibc even picks code by CPU feature),
// while the IEEE basic operations are exactly rounded everywhere, so clouds
// built on these stay bit-identical across machines. Accuracy is far beyond
// what a synthetic scene needs.
#include <cmath>
#include <initializer_list>
#include <numbers>

namespace sspc::tools {

// sin(t) to within 1e-9 for |t| < 1e6.
inline double portable_sin(double t) {
  constexpr double kPi = std::numbers::pi;
  // Reduce to [-pi, pi], then fold onto [-pi/2, pi/2] by sin(pi - x) = sin(x).
  double x = t - 2.0 * kPi * std::nearbyint(t / (2.0 * kPi));
  if (x > 0.5 * kPi) x = kPi - x;
  if (x < -0.5 * kPi) x = -kPi - x;
  // Taylor series to x^13: its remainder at pi/2 is below 1e-9.
  const double x2 = x * x;
  double p = 1.0 / 6227020800.0;
  p = p * -x2 + 1.0 / 39916800.0;
  p = p * x2 - 1.0 / 362880.0;
  p = p * x2 + 1.0 / 5040.0;
  p = p * x2 - 1.0 / 120.0;
  p = p * x2 + 1.0 / 6.0;
  return x - x * x2 * p;
}

inline double portable_cos(double t) {
  return portable_sin(t + 0.5 * std::numbers::pi);
}

// Natural logarithm of a positive finite u, to within 1e-14 relative.
inline double portable_log(double u) {
  int exponent = 0;
  double m = std::frexp(u, &exponent);  // exact: u = m 2^exponent, m in [0.5, 1)
  if (m < std::numbers::sqrt2 / 2) {
    m *= 2.0;
    --exponent;
  }
  // log m = 2 atanh(s) with |s| <= 0.172, whose series converges fast.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 17.0;
  for (const double k : {15.0, 13.0, 11.0, 9.0, 7.0, 5.0, 3.0, 1.0}) p = p * s2 + 1.0 / k;
  return exponent * std::numbers::ln2 + 2.0 * s * p;
}

// atan2(y, x) in [-pi, pi], to within 1e-11; 0 for (0, 0).
inline double portable_atan2(double y, double x) {
  constexpr double kPi = std::numbers::pi;
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool steep = ay > ax;
  double t = steep ? ax / ay : ay / ax;  // in [0, 1]
  double base = 0.0;
  if (t > std::numbers::sqrt2 - 1.0) {  // atan t = pi/4 + atan((t - 1) / (t + 1))
    base = 0.25 * kPi;
    t = (t - 1.0) / (t + 1.0);
  }
  // Halve the angle once more, then |t| < 0.2 and a short series suffices.
  t = t / (1.0 + std::sqrt(1.0 + t * t));
  const double t2 = t * t;
  double p = -1.0 / 15.0;
  p = p * t2 + 1.0 / 13.0;
  p = p * t2 - 1.0 / 11.0;
  p = p * t2 + 1.0 / 9.0;
  p = p * t2 - 1.0 / 7.0;
  p = p * t2 + 1.0 / 5.0;
  p = p * t2 - 1.0 / 3.0;
  p = p * t2 + 1.0;
  double angle = base + 2.0 * t * p;
  if (steep) angle = 0.5 * kPi - angle;
  if (x < 0.0) angle = kPi - angle;
  return y < 0.0 ? -angle : angle;
}

}  // namespace sspc::tools
