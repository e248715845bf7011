#include "engine/codec/sensor_locator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "engine/geometry/point_hash_grid.hpp"

namespace sspc::engine {

namespace {

constexpr double kDegree = std::numbers::pi / 180;
// Points the search looks at: a stride through the frame (the scorer's time
// is the locator's).
constexpr std::size_t kSearchPoints = 4096, kCoarsePoints = 1024;
// The finest elevation bin: rings of calibrated sensors are sharper, and
// ring spacings are wider (0.1 degree and up).
constexpr double kFineBin = 0.04 * kDegree;
// A point's neighbour along its ring is looked for this far (metres); at
// least this many points must have one, and the lines' meeting point is
// refit this many times with outliers weighed down.
constexpr double kNeighbourReach = 2.0;
constexpr std::size_t kMinLines = 64;
constexpr int kRobustRounds = 6;
// The sensor stands at least this high over the ground; tilts are first
// tried this far each way at this pitch.
constexpr double kLowestMount = 0.4;
constexpr double kGridTilt = 0.06, kGridTiltPitch = 0.004;
constexpr double kTiltGridBin = 0.2 * kDegree;
// The ground is this quantile of the heights within this of the meeting
// point. The sensor stands above it: seen from a point on the road, the
// whole road is one flat "ring", which no search may take for the sensor.
constexpr double kHeightReach = 15.0, kGroundQuantile = 0.1;
// The position and the tilt are refined from these steps (metres,
// radians) to a fortieth of them, at this bin.
constexpr double kFirstStep = 0.2, kLastStep = 0.005;
constexpr double kFirstTiltStep = 0.002;
constexpr double kTiltBin = 0.1 * kDegree;
constexpr int kMaxMovesPerStep = 24;
// Uniformly spread elevations gather 20 times the pairs in a bin 20 times
// wider; a sensor's rings, whose beams leave from a few centimetres apart,
// fewer (4 to 9 times on synthetic frames of 16 to 128 lasers, more when
// the tilt is off by a little).
constexpr double kWideBin = 20 * kFineBin, kMaxWideGain = 15;
// A tilt under this (radians), or that raises the concentration by less
// than this share, is dropped: beams leaving from a few centimetres apart
// smear the rings as much, and the upright form is readable by older
// decoders.
constexpr double kMinTilt = 0.003, kTiltGain = 0.03;
constexpr double kMaxTilt = 0.5;  // radians the search goes to
// The share of a frame's points one ring may count for in the score.
constexpr double kMaxRingShare = 1.0 / 16;

// Up to `most` points at an even stride; `shifted`: halfway between those
// (others than the search looked at, when there are enough).
std::vector<double> strided(std::span<const double> xyz, std::size_t most, bool shifted = false) {
  const std::size_t n = xyz.size() / 3;
  const std::size_t stride = std::max<std::size_t>(1, (n + most - 1) / most);
  std::vector<double> out;
  out.reserve(3 * std::min(n, most));
  for (std::size_t i = shifted ? stride / 2 : 0; i < n; i += stride) out.insert(out.end(), &xyz[3 * i], &xyz[3 * i + 3]);
  return out;
}

// A step from a sampled point to its nearest neighbour: on a spinning
// sensor's frame mostly the next shot along the same ring.
struct ScanStep {
  const double* from;
  const double* to;
};

// The two nearest points within kNeighbourReach of a sampled point, by
// distance and then index, looked for first within smaller reaches on grids
// of cells that size: when two lie within a smaller reach they are the
// nearest within the whole reach too, whichever reach it was. A grid of the
// whole reach's cells read every point of a ring's dense stretch near the
// sensor for each query (two thirds of the locator's time on KITTI), and a
// grid of kFirstReach every point of a frame smaller than that (an object
// scan in metres: a tenth of the merged bunny's encode); the first reach
// follows the points' own spacing where that is finer. Each grid is built
// only for the points that need it.
class NearestTwo {
 public:
  explicit NearestTwo(std::span<const double> xyz) : xyz_(xyz) {
    const double spaced = spacing_reach(xyz);
    if (spaced < kFirstReach) reaches_.push_back(spaced);
    reaches_.push_back(kFirstReach);
    reaches_.push_back(kNeighbourReach);
    grids_.resize(reaches_.size());
  }

  const std::vector<Neighbour>& of(const double* p) {
    for (std::size_t r = 0; r < reaches_.size(); ++r) {
      if (!grids_[r]) grids_[r].emplace(xyz_, reaches_[r]);
      const bool whole_reach = r + 1 == reaches_.size();
      if (grids_[r]->nearest_within(p, reaches_[r], 2, found_) >= 2 || whole_reach) break;
    }
    return found_;
  }

 private:
  static constexpr double kFirstReach = kNeighbourReach / 8;
  // A reach that holds a few of the points' neighbours: n points over a
  // surface as wide as their box lie about side / sqrt(n) apart. Only the
  // cost depends on it; 0 or NaN (one point, a degenerate box) leaves
  // kFirstReach first.
  static double spacing_reach(std::span<const double> xyz) {
    constexpr double kSpacings = 4;
    const std::size_t n = xyz.size() / 3;
    if (n < 2) return kFirstReach;
    double side = 0;
    for (int a = 0; a < 3; ++a) {
      double lo = xyz[a], hi = xyz[a];
      for (std::size_t i = 0; i < n; ++i) {
        lo = std::min(lo, xyz[3 * i + a]);
        hi = std::max(hi, xyz[3 * i + a]);
      }
      side = std::max(side, hi - lo);
    }
    const double reach = kSpacings * side / std::sqrt(static_cast<double>(n));
    return reach > 0 ? reach : kFirstReach;
  }

  std::span<const double> xyz_;
  std::vector<double> reaches_;  // ascending, the whole reach last
  std::vector<std::optional<PointHashGrid>> grids_;
  std::vector<Neighbour> found_;
};

std::vector<ScanStep> scan_steps(std::span<const double> xyz, std::span<const double> sample) {
  NearestTwo nearest(xyz);
  std::vector<ScanStep> steps;
  for (std::size_t i = 0; i < sample.size(); i += 3) {
    const double* p = &sample[i];
    // The point itself is its own nearest (distance 0): the other is the neighbour.
    const std::vector<Neighbour>& near = nearest.of(p);
    if (near.size() < 2) continue;
    const Neighbour& n = near[0].squared_distance > 0 ? near[0] : near[1];
    if (n.squared_distance > 0) steps.push_back({p, &xyz[3 * static_cast<std::size_t>(n.index)]});
  }
  return steps;
}

// One linear constraint a·x = b on the unknowns x of a fit, with a weight.
struct Constraint {
  std::array<double, 2> a;
  double b, weight;
};

// The least-squares solution of the constraints in `dims` (1 or 2)
// unknowns, refit with Cauchy weights on the residuals (outliers weighed
// down); nothing when the constraints do not fix it.
std::optional<std::array<double, 2>> robust_fit(const std::vector<Constraint>& rows, int dims) {
  if (rows.size() < kMinLines) return std::nullopt;
  std::array<double, 2> x{};
  double scale = 0;  // 0 before the first fit
  for (int round = 0; round < kRobustRounds; ++round) {
    double a00 = 0, a01 = 0, a11 = 0, b0 = 0, b1 = 0;
    for (const Constraint& c : rows) {
      double w = c.weight;
      if (scale > 0) {
        const double r = (c.a[0] * x[0] + c.a[1] * x[1] - c.b) / scale;
        w /= 1 + r * r;
      }
      a00 += w * c.a[0] * c.a[0], a01 += w * c.a[0] * c.a[1], a11 += w * c.a[1] * c.a[1];
      b0 += w * c.a[0] * c.b, b1 += w * c.a[1] * c.b;
    }
    if (dims == 1) {
      if (!(a00 > 0)) return std::nullopt;
      x = {b0 / a00, 0};
    } else {
      const double det = a00 * a11 - a01 * a01;
      if (!(det > 1e-9 * (a00 + a11) * (a00 + a11))) return std::nullopt;
      x = {(a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det};
    }
    std::vector<double> residuals;
    residuals.reserve(rows.size());
    for (const Constraint& c : rows) residuals.push_back(std::abs(c.a[0] * x[0] + c.a[1] * x[1] - c.b));
    auto mid = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
    std::nth_element(residuals.begin(), mid, residuals.end());
    scale = std::max(1e-9, *mid);
  }
  return x;
}

// Where the lines through the points across their scan steps meet, in x-y:
// a step along a ring is across the ray, so the line perpendicular to it
// through the point runs to the sensor. (A step to the next ring or up a
// wall is an outlier the fit weighs down.)
std::optional<std::array<double, 2>> radial_centre(const std::vector<ScanStep>& steps) {
  std::vector<Constraint> rows;
  for (const ScanStep& s : steps) {
    const double dx = s.to[0] - s.from[0], dy = s.to[1] - s.from[1], dz = s.to[2] - s.from[2];
    const double horizontal2 = dx * dx + dy * dy;
    if (!(horizontal2 > 0)) continue;
    const double h = std::sqrt(horizontal2);
    // t·c = t·p, t the unit step in x-y, weighed by how level the step is.
    rows.push_back({{dx / h, dy / h}, (dx * s.from[0] + dy * s.from[1]) / h, horizontal2 / (horizontal2 + dz * dz)});
  }
  return robust_fit(rows, 2);
}

// The sensor's height over (x, y): both ends of a step along a ring share
// an elevation, (z_p − z)/ρ_p = (z_q − z)/ρ_q, linear in z; steps whose
// ends are about as far from the sensor (a ring on the road) say nothing
// of it and weigh nothing.
std::optional<double> sensor_height(const std::vector<ScanStep>& steps, const std::array<double, 2>& centre) {
  std::vector<Constraint> rows;
  for (const ScanStep& s : steps) {
    const double rp = std::hypot(s.from[0] - centre[0], s.from[1] - centre[1]);
    const double rq = std::hypot(s.to[0] - centre[0], s.to[1] - centre[1]);
    rows.push_back({{rp - rq, 0}, s.to[2] * rp - s.from[2] * rq, 1});
  }
  const auto z = robust_fit(rows, 1);
  if (!z) return std::nullopt;
  return (*z)[0];
}

// The height of the ground about (x, y): a low quantile of the heights of
// the points within kHeightReach of it in x-y.
double ground_near(std::span<const double> xyz, const std::array<double, 2>& centre) {
  std::vector<double> z;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    if (std::hypot(xyz[i] - centre[0], xyz[i + 1] - centre[1]) <= kHeightReach) z.push_back(xyz[i + 2]);
  if (z.empty()) return 0;
  auto at = z.begin() + static_cast<std::ptrdiff_t>(kGroundQuantile * static_cast<double>(z.size() - 1));
  std::nth_element(z.begin(), at, z.end());
  return *at;
}

// The scorer: a histogram of the sines of elevation, reused between calls.
// Standing at an origin keeps each point's offset from it and its length,
// so the scores of poses there (every tilt of the grid, a refinement's
// turns) skip the square root; the sums are the same.
class RingScorer {
 public:
  explicit RingScorer(std::span<const double> xyz) : xyz_(xyz) {}

  void stand_at(const std::array<double, 3>& origin) {
    standing_ = origin;
    offsets_.clear();
    for (std::size_t i = 0; i < xyz_.size(); i += 3) {
      const Offset o = offset(&xyz_[i], origin);
      if (o.r > 0) offsets_.push_back(o);
    }
    standing_valid_ = true;
  }

  double operator()(const SensorPose& pose, double bin) {
    const double ca = std::cos(pose.tilt[0]), sa = std::sin(pose.tilt[0]);
    const double cb = std::cos(pose.tilt[1]), sb = std::sin(pose.tilt[1]);
    const double axis[3] = {sb * ca, -sa, cb * ca};  // Ry(b)·Rx(a)·z
    const auto bins = static_cast<std::size_t>(2.0 / bin) + 2;
    counts_.clear();
    counts_.resize(bins, 0);
    std::size_t n = 0;
    const auto count = [&](const Offset& o) {
      const double s = (axis[0] * o.d[0] + axis[1] * o.d[1] + axis[2] * o.d[2]) / o.r;  // in [-1, 1]
      ++counts_[std::min(bins - 1, static_cast<std::size_t>((s + 1.0) / bin))];
      ++n;
    };
    if (standing_valid_ && pose.origin == standing_) {
      for (const Offset& o : offsets_) count(o);
    } else {
      for (std::size_t i = 0; i < xyz_.size(); i += 3) {
        const Offset o = offset(&xyz_[i], pose.origin);
        if (o.r > 0) count(o);
      }
    }
    if (n == 0) return 0;
    // Pairs within neighbouring bins: a ring narrower than a bin counts
    // whole wherever the bin edges fall. No ring counts for more than a
    // sixteenth of the points: seen from a point on a plane (the road) the
    // whole plane is one flat "ring", and the cap keeps it from winning.
    const double cap = static_cast<double>(n) * kMaxRingShare;
    double pairs = 0;
    for (std::size_t b = 0; b + 1 < bins; ++b) {
      const double c = std::min(cap, static_cast<double>(counts_[b]) + static_cast<double>(counts_[b + 1]));
      pairs += c * c;
    }
    return pairs / (2.0 * static_cast<double>(n) * static_cast<double>(n));
  }

 private:
  struct Offset {
    double d[3];
    double r;
  };
  static Offset offset(const double* p, const std::array<double, 3>& origin) {
    Offset o{{p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]}, 0};
    o.r = std::sqrt(o.d[0] * o.d[0] + o.d[1] * o.d[1] + o.d[2] * o.d[2]);
    return o;
  }

  std::span<const double> xyz_;
  std::vector<std::uint32_t> counts_;
  std::array<double, 3> standing_{};
  bool standing_valid_ = false;
  std::vector<Offset> offsets_;
};

// The tilt that sharpens the rings most about `pose`'s position.
SensorPose tilt_grid(std::span<const double> sample, SensorPose pose) {
  RingScorer score(sample);
  score.stand_at(pose.origin);
  const int reach = static_cast<int>(std::lround(kGridTilt / kGridTiltPitch));
  SensorPose best = pose;
  double best_score = score(pose, kTiltGridBin);
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      SensorPose p = pose;
      p.tilt = {i * kGridTiltPitch, j * kGridTiltPitch};
      const double s = score(p, kTiltGridBin);
      if (s > best_score) best_score = s, best = p;
    }
  return best;
}

// Moves the sensor across (x, y) and turns its tilt, one coordinate at a
// time, while that sharpens the rings, halving the steps when no move does;
// `tilt` false keeps it upright. (Its height stays the fit's: seen from
// nearer the road, the road's rings merge into one, which would win.)
SensorPose refine(std::span<const double> sample, SensorPose pose, bool tilt) {
  RingScorer score(sample);
  score.stand_at(pose.origin);
  double current = score(pose, kTiltBin);
  double step = kFirstStep, tilt_step = kFirstTiltStep;
  for (; step >= kLastStep; step /= 2, tilt_step /= 2) {
    for (int move = 0; move < kMaxMovesPerStep; ++move) {
      SensorPose best = pose;
      double best_score = current;
      for (int axis = 0; axis < (tilt ? 4 : 2); ++axis)
        for (const double sign : {-1.0, 1.0}) {
          SensorPose p = pose;
          if (axis < 2) p.origin[static_cast<std::size_t>(axis)] += sign * step;
          else p.tilt[static_cast<std::size_t>(axis - 2)] = std::clamp(p.tilt[static_cast<std::size_t>(axis - 2)] + sign * tilt_step, -kMaxTilt, kMaxTilt);
          const double s = score(p, kTiltBin);
          if (s > best_score) best_score = s, best = p;
        }
      if (best_score <= current) break;
      if (best.origin != pose.origin) score.stand_at(best.origin);
      pose = best;
      current = best_score;
    }
  }
  return pose;
}

}  // namespace

double ring_concentration(std::span<const double> xyz, const SensorPose& pose, double bin) {
  RingScorer score(xyz);
  return score(pose, bin);
}

std::optional<SensorPose> locate_sensor(std::span<const double> xyz) {
  if (xyz.size() / 3 < kMinLocatorPoints) return std::nullopt;
  for (const double v : xyz)
    if (!std::isfinite(v)) return std::nullopt;
  const std::vector<double> coarse = strided(xyz, kCoarsePoints);
  const std::vector<double> sample = strided(xyz, kSearchPoints);
  const std::vector<ScanStep> steps = scan_steps(xyz, sample);
  const std::optional<std::array<double, 2>> centre = radial_centre(steps);
  if (!centre) return std::nullopt;
  const std::optional<double> height = sensor_height(steps, *centre);
  // A sensor sees the ground from above it.
  if (!height || !(*height >= ground_near(xyz, *centre) + kLowestMount)) return std::nullopt;
  SensorPose pose;
  pose.origin = {(*centre)[0], (*centre)[1], *height};
  RingScorer score(sample);
  const SensorPose tilted = refine(sample, tilt_grid(coarse, pose), true);
  pose = refine(sample, pose, false);
  if (std::hypot(tilted.tilt[0], tilted.tilt[1]) >= kMinTilt &&
      score(tilted, kTiltBin) > (1 + kTiltGain) * score(pose, kTiltBin))
    pose = tilted;
  // Elevations that gather no more at a fine bin than a uniform spread does
  // are no rings; judged on points the search did not fit the pose to.
  const std::vector<double> check = strided(xyz, kSearchPoints, true);
  RingScorer judge(check);
  if (!(judge(pose, kWideBin) < kMaxWideGain * judge(pose, kFineBin))) return std::nullopt;
  return pose;
}

}  // namespace sspc::engine
