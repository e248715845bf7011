#include "tools/synth/relief_ornaments.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/synth/portable_math.hpp"

namespace sspc::tools {
namespace {

constexpr double kPi = std::numbers::pi;

// Rosette proportions, as fractions of its radius unless stated in metres.
constexpr double kPetalInner = 0.42;  // petal outline between two petals
constexpr double kPetalHeight = 0.0018;
constexpr double kBossRadius = 0.26;
constexpr double kBossHeight = 0.0030;
constexpr double kGroundDepth = 0.0003;  // disc sunk under the petals
constexpr double kRingCentre = 1.13;
constexpr double kRingHalfWidth = 0.07;
constexpr double kRingDepth = 0.0006;
constexpr double kMidribDepth = 0.00025;
constexpr double kMidribHalfWidth = 0.00035;  // metres

// Rounded petals have a smooth outline; pointed ones a triangular one whose
// tips and ridges are creases, so the field mixes smooth and sharp features.
double petal_outline(double f, bool pointed) {
  if (pointed) return kPetalInner + (1.0 - kPetalInner) * (1.0 - 2.0 * std::abs(f));
  return kPetalInner + (1.0 - kPetalInner) * std::sqrt(std::max(0.0, portable_cos(kPi * f)));
}

double petal_relief(double rho, double f, double radius, const RosetteShape& shape) {
  const double outline = petal_outline(f, shape.pointed);
  if (rho >= outline) return 0.0;
  const double t = rho / outline;
  if (shape.pointed) {
    // Facets meeting on a ridge along the petal axis.
    return kPetalHeight * std::sqrt(1.0 - t) * (1.0 - 0.9 * std::abs(f));
  }
  // A cushion with a steep rim, grooved along its axis.
  double h = kPetalHeight * std::sqrt(1.0 - t * t * t * t);
  const double lateral = rho * radius * std::abs(portable_sin(2.0 * kPi * f / shape.petals));
  if (rho > 0.3 && lateral < kMidribHalfWidth)
    h -= kMidribDepth * (1.0 - lateral / kMidribHalfWidth);
  return h;
}

}  // namespace

double rosette_relief(double u, double v, const RosetteShape& shape) {
  const double radius = shape.radius;
  const double rho = std::sqrt(u * u + v * v) / radius;
  if (rho >= kRingCentre + kRingHalfWidth) return 0.0;
  if (rho > 1.0) {
    const double ring = std::abs(rho - kRingCentre);
    return ring < kRingHalfWidth ? -kRingDepth * (1.0 - ring / kRingHalfWidth) : 0.0;
  }
  const double theta = portable_atan2(v, u) - shape.rotation;
  const double w = theta * shape.petals / (2.0 * kPi);
  const double f = w - std::round(w);  // offset to the nearest petal axis
  double h = -kGroundDepth + petal_relief(rho, f, radius, shape);
  if (rho < kBossRadius) {
    const double s = rho / kBossRadius;
    h = std::max(h, kBossHeight * std::sqrt(1.0 - s * s));
  }
  return h;
}

namespace {

constexpr double kFieldXMin = -0.092;
constexpr double kColumnPitch = 0.046;
constexpr double kRowCentres[2] = {0.021, -0.009};
constexpr double kRowSplit = 0.006;
constexpr double kRosetteRadius = 0.0105;

}  // namespace

RosetteField::RosetteField() {
  constexpr int kPetals[] = {6, 8, 5, 12, 8, 6, 10, 5};
  constexpr double kScale[] = {1.0, 0.92, 1.06, 0.88, 0.96, 1.1, 0.9, 1.02};
  constexpr double kRotation[] = {0.0, 0.3, 0.7, 0.15, 0.5, 0.9, 0.2, 1.1};
  constexpr bool kPointed[] = {false, true, false, false, true, false, true, false};
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    shapes_[i] = {kPetals[i], kRosetteRadius * kScale[i], kRotation[i], kPointed[i]};
}

double RosetteField::relief(double x, double y) const {
  if (y < kYMin || y > kYMax) return 0.0;
  const double s = (x - kFieldXMin) / kColumnPitch;
  if (s < 0.0 || s >= kColumns) return 0.0;
  const int column = static_cast<int>(s);
  const int row = y > kRowSplit ? 0 : 1;
  const double cx = kFieldXMin + (column + 0.5) * kColumnPitch;
  return rosette_relief(x - cx, y - kRowCentres[row], shapes_[row * kColumns + column]);
}

namespace {

constexpr double kMouldingXMin = -0.090, kMouldingXMax = 0.090;

// Bead-and-reel proportions, metres.
constexpr double kBeadPitch = 0.0095;
constexpr double kBeadHalfLength = 0.0030, kBeadHalfWidth = 0.0026;
constexpr double kBeadHeight = 0.0015;
constexpr double kReelOffset = 0.0009;  // from the cell boundary
constexpr double kReelHalfLength = 0.00055, kReelHalfWidth = 0.0024;
constexpr double kReelHeight = 0.0011;

double ellipsoid_cap(double u, double v, double a, double b, double height) {
  const double q = (u / a) * (u / a) + (v / b) * (v / b);
  return q < 1.0 ? height * std::sqrt(1.0 - q) : 0.0;
}

// Rope proportions, metres.
constexpr double kRopeHeight = 0.0009;
constexpr double kStrandPitch = 0.0021;
constexpr double kStrandSlant = 0.8;
constexpr double kStrandCrease = 0.38;  // share of the height lost between strands

}  // namespace

double BeadAndReel::relief(double x, double y) const {
  const double v = y - kYCentre;
  if (std::abs(v) >= kHalfHeight || x < kMouldingXMin || x >= kMouldingXMax) return 0.0;
  const double s = (x - kMouldingXMin) / kBeadPitch;
  const double cell = std::floor(s);
  const double u = (s - cell - 0.5) * kBeadPitch;
  // Hand-carved beads are not all alike.
  const double size = 1.0 + 0.07 * portable_sin(0.9 * cell);
  const double bead =
      ellipsoid_cap(u, v, kBeadHalfLength * size, kBeadHalfWidth * size, kBeadHeight * size);
  const double reel_centre = 0.5 * kBeadPitch - kReelOffset;
  const double reel =
      ellipsoid_cap(std::abs(u) - reel_centre, v, kReelHalfLength, kReelHalfWidth, kReelHeight);
  return std::max(bead, reel);
}

double RopeMoulding::relief(double x, double y) const {
  const double v = y - kYCentre;
  if (std::abs(v) >= kHalfHeight || x < kMouldingXMin || x >= kMouldingXMax) return 0.0;
  const double t = v / kHalfHeight;
  const double phase = (x + kStrandSlant * v) / kStrandPitch;
  const double f = phase - std::round(phase);
  const double strand =
      (1.0 - kStrandCrease) + kStrandCrease * std::sqrt(std::max(0.0, 1.0 - 4.0 * f * f));
  return kRopeHeight * std::sqrt(1.0 - t * t) * strand;
}

}  // namespace sspc::tools
