#include "tools/synth/spinning_scan.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <string>

#include "error/error.hpp"
#include "tools/synth/portable_math.hpp"
#include "tools/synth/sample_random.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kShotSalt = 0x6C6964617273686Full;       // "lidarsho"
constexpr std::uint64_t kCalibrationSalt = 0x6C69646172636Cull;  // "lidarcl"
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
// Upper and lower blocks of lasers, elevation of the first and last of
// each, degrees, and the height of the beams' origins above the sensor's.
constexpr int kBlockLasers = kSpinningLasers / 2;
constexpr double kUpperTop = 2.0, kUpperBottom = -8.3, kLowerTop = -8.8, kLowerBottom = -24.8;
constexpr double kUpperLow = 0.13, kUpperHigh = 0.20, kLowerLow = 0.03, kLowerHigh = 0.10;
constexpr double kElevationWiggle = 0.02;  // degrees each way, of a laser off its nominal
constexpr double kLeadLimit = 0.3;         // pitches each way
constexpr double kShotJitter = 0.005;      // degrees each way, at most a tenth of the pitch
// Columns of the pass that estimates the share of shots that return.
constexpr std::uint64_t kProbeColumns = 720;
// Surplus aimed for over the requested count, so that one counting pass
// nearly always suffices; the surplus is then thinned out evenly.
constexpr double kSurplus = 0.005;
constexpr int kMaxSweepAttempts = 40;
constexpr double kMaxOutlierShare = 0.5;
constexpr double kOutlierNearest = 1.5;  // spurious returns lie this far out at least, metres
constexpr double kFoliageReach = 0.5;    // of its chord, a beam gets at most into a crown

// Share of the shots on each StreetSurface that give no return: dark
// asphalt, glass that the beam passes or mirrors away, glossy paint, leaves.
constexpr double kDropout[] = {
    0.03,  // Road
    0.01,  // Sidewalk
    0.01,  // Facade
    0.45,  // Glass
    0.12,  // Car
    0.03,  // Pole
    0.15,  // Foliage
};
static_assert(std::size(kDropout) == static_cast<std::size_t>(StreetSurface::Foliage) + 1);

double dropout(StreetSurface surface) { return kDropout[static_cast<std::size_t>(surface)]; }

void check_options(const SpinningScanOptions& o) {
  const std::string where = "lidar scan: ";
  if (o.points < 1 || o.points > kMaxScanPoints)
    throw Error(ErrorCode::InvalidArgument, where + "point count " + std::to_string(o.points) +
                                                " outside [1, " + std::to_string(kMaxScanPoints) +
                                                "]");
  if (!std::isfinite(o.noise) || o.noise > kMaxRangeNoise)
    throw Error(ErrorCode::InvalidArgument, where + "range noise " + std::to_string(o.noise) +
                                                " m is not finite or exceeds 0.25 m");
  if (!(o.outlier_share >= 0.0 && o.outlier_share <= kMaxOutlierShare))
    throw Error(ErrorCode::InvalidArgument,
                where + "outlier share " + std::to_string(o.outlier_share) + " outside [0, 0.5]");
}

}  // namespace

SpinningLasers::SpinningLasers() {
  SplitMix64 rng(stream_key(0, kCalibrationSalt));
  for (int i = 0; i < kSpinningLasers; ++i) {
    const bool upper = i < kBlockLasers;
    const double k = static_cast<double>(upper ? i : i - kBlockLasers) / (kBlockLasers - 1);
    const double nominal = upper ? kUpperTop + k * (kUpperBottom - kUpperTop)
                                 : kLowerTop + k * (kLowerBottom - kLowerTop);
    SpinningLaser& laser = lasers_[i];
    laser.elevation = (nominal + rng.uniform(-kElevationWiggle, kElevationWiggle)) * kDegree;
    laser.height = upper ? rng.uniform(kUpperLow, kUpperHigh) : rng.uniform(kLowerLow, kLowerHigh);
    laser.lead = rng.uniform(-kLeadLimit, kLeadLimit);
    laser.cos_elevation = portable_cos(laser.elevation);
    laser.sin_elevation = portable_sin(laser.elevation);
  }
}

double SpinningLasers::highest() const {
  double h = lasers_[0].height;
  for (const SpinningLaser& laser : lasers_) h = std::max(h, laser.height);
  return h;
}

// What a shot that returned carries on to its point: the range it measured
// and its own random stream, continued past the decisions already made.
struct SpinningScanGenerator::Shot {
  double range = 0;
  double direction[3] = {0, 0, 0};
  double height = 0;
  SplitMix64 rng{0};
};

// Within a column the lasers fire one after another, each at its own lead,
// so a ring's azimuths stay strictly decreasing inside (-pi, pi): the lead
// and the jitter together never shift a shot by half a pitch.
SpinningScanGenerator::Sweep SpinningScanGenerator::Sweep::of(std::uint64_t columns) {
  Sweep s;
  s.columns = columns;
  s.pitch = 2.0 * kPi / static_cast<double>(columns);
  s.jitter = std::min(kShotJitter * kDegree, 0.1 * s.pitch);
  return s;
}

// The options are checked before they size the sweep.
SpinningScanGenerator::SpinningScanGenerator(const SpinningScanOptions& options)
    : scene_((check_options(options), options.seed)),
      points_(options.points),
      key_(stream_key(options.seed, kShotSalt)),
      noise_(options.noise < 0.0 ? kDefaultRangeNoise : options.noise),
      outlier_share_(options.outlier_share) {
  choose_sweep();
}

bool SpinningScanGenerator::shoot(const Sweep& sweep, int laser, std::uint64_t column,
                                  Shot& shot) const {
  const SpinningLaser& l = lasers_[laser];
  shot.rng = SplitMix64(sample_key(key_, static_cast<std::uint64_t>(laser), column));
  const double jitter = sweep.jitter * (2.0 * shot.rng.uniform() - 1.0);
  // Column 0 looks behind the car; the sweep turns clockwise seen from above.
  const double azimuth = kPi - (static_cast<double>(column) + 0.5 + l.lead) * sweep.pitch + jitter;
  shot.direction[0] = l.cos_elevation * portable_cos(azimuth);
  shot.direction[1] = l.cos_elevation * portable_sin(azimuth);
  shot.direction[2] = l.sin_elevation;
  shot.height = l.height;
  const StreetRay ray{{0.0, 0.0, l.height},
                      {shot.direction[0], shot.direction[1], shot.direction[2]}};
  const StreetHit hit = scene_.cast(ray, kLidarMaxRange);
  if (!hit.hit()) return false;
  double range = hit.range;
  if (hit.depth > 0.0) range += kFoliageReach * hit.depth * shot.rng.uniform();
  if (range > kLidarMaxRange) return false;
  if (shot.rng.uniform() < dropout(hit.surface)) return false;
  shot.range = range;
  return true;
}

std::uint64_t SpinningScanGenerator::count_returns(const Sweep& sweep) const {
  std::uint64_t count = 0;
  Shot shot;
  for (int laser = 0; laser < kSpinningLasers; ++laser)
    for (std::uint64_t column = 0; column < sweep.columns; ++column)
      count += shoot(sweep, laser, column, shot);
  return count;
}

void SpinningScanGenerator::choose_sweep() {
  const double target = static_cast<double>(points_) * (1.0 + kSurplus);
  const double shots = static_cast<double>(kSpinningLasers);
  const double probe =
      static_cast<double>(std::max<std::uint64_t>(1, count_returns(Sweep::of(kProbeColumns))));
  const double share = probe / (shots * static_cast<double>(kProbeColumns));
  double columns = std::max(1.0, std::ceil(target / (shots * share)));
  for (int attempt = 0; attempt < kMaxSweepAttempts; ++attempt) {
    const Sweep sweep = Sweep::of(static_cast<std::uint64_t>(columns));
    const std::uint64_t count = count_returns(sweep);
    if (count >= points_) {
      sweep_ = sweep;
      candidates_ = count;
      return;
    }
    // Too few columns: add by the shortfall, and always at least one.
    const double grow = count == 0 ? 4.0 : target / static_cast<double>(count);
    columns = std::max(columns + 1.0, std::ceil(columns * grow));
  }
  throw Error(ErrorCode::Internal,
              "lidar scan: no sweep yields " + std::to_string(points_) + " points");
}

void SpinningScanGenerator::emit(Shot& shot, io::PointBlock& block) const {
  double range = shot.range;
  if (shot.rng.uniform() < outlier_share_)
    range = shot.rng.uniform(std::min(kOutlierNearest, range), range);  // dust, spray
  else
    range += noise_ * shot.rng.normal();
  block.xyz.insert(block.xyz.end(), {range * shot.direction[0], range * shot.direction[1],
                                     shot.height + range * shot.direction[2]});
}

// Moves to the next shot in sensor order; laser_ == kSpinningLasers past the last.
void SpinningScanGenerator::advance() {
  if (++column_ < sweep_.columns) return;
  column_ = 0;
  ++laser_;
}

std::size_t SpinningScanGenerator::next(io::PointBlock& block, std::size_t max_points) {
  if (max_points == 0)
    throw Error(ErrorCode::InvalidArgument, "lidar scan: block of 0 points requested");
  block.clear();
  const std::uint64_t want = std::min<std::uint64_t>(max_points, points_ - emitted_);
  // A caller may ask for everything at once; grow as needed past one block.
  constexpr std::uint64_t kReserveLimit = 65536;
  block.xyz.reserve(3 * std::min(want, kReserveLimit));
  std::uint64_t produced = 0;
  Shot shot;
  while (produced < want) {
    if (laser_ >= kSpinningLasers)
      throw Error(ErrorCode::Internal,
                  "lidar scan: frame exhausted after " + std::to_string(emitted_) + " points");
    const bool returned = shoot(sweep_, laser_, column_, shot);
    advance();
    if (!returned) continue;
    // Even thinning: keeps exactly points_ of the candidates_ returns.
    thinning_ += points_;
    if (thinning_ < candidates_) continue;
    thinning_ -= candidates_;
    emit(shot, block);
    ++produced;
    ++emitted_;
  }
  return static_cast<std::size_t>(produced);
}

}  // namespace sspc::tools
