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
constexpr double kUpperTop = 2.0, kUpperBottom = -8.3, kLowerTop = -8.8, kLowerBottom = -24.8;
constexpr double kUpperLow = 0.13, kUpperHigh = 0.20, kLowerLow = 0.03, kLowerHigh = 0.10;
// One head's lasers (uniform and uneven elevations) leave from this high
// above the sensor's origin, metres.
constexpr double kHeadLow = 0.04, kHeadHigh = 0.08;
// Uneven elevations are this many times denser within the band, degrees.
constexpr double kBandTop = 2.0, kBandBottom = -8.0, kBandDensity = 3.0;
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
  if (o.lasers != 16 && o.lasers != 32 && o.lasers != 64 && o.lasers != 128)
    throw Error(ErrorCode::InvalidArgument,
                where + "laser count " + std::to_string(o.lasers) + " is not 16, 32, 64 or 128");
  if (o.mount_height && !(*o.mount_height >= kMinMountHeight && *o.mount_height <= kMaxMountHeight))
    throw Error(ErrorCode::InvalidArgument, where + "mount height " + std::to_string(*o.mount_height) +
                                                " m outside [0.3, 10]");
}

// A one-head sensor's field of view, degrees (top, bottom), by laser count:
// those of common 16-, 32-, 64- and 128-laser sensors.
struct FieldOfView {
  double top, bottom;
};
FieldOfView field_of_view(int lasers) {
  switch (lasers) {
    case 16: return {15.0, -15.0};
    case 32: return {10.67, -30.67};
    case 64: return {kUpperTop, kLowerBottom};
    default: return {15.0, -25.0};
  }
}

// The elevation (degrees) of laser i of n, evenly spread over the field of
// view in a measure that weighs the band kBandDensity times (1: uniform).
double head_elevation(int i, int n, const FieldOfView& view, double band_density) {
  const double band_top = std::min(kBandTop, view.top), band_bottom = std::max(kBandBottom, view.bottom);
  const double above = view.top - band_top, band = band_top - band_bottom;
  const double total = above + band_density * band + (band_bottom - view.bottom);
  double w = total * static_cast<double>(i) / static_cast<double>(n - 1);  // measure from the top
  if (w <= above) return view.top - w;
  w -= above;
  if (w <= band_density * band) return band_top - w / band_density;
  return band_bottom - (w - band_density * band);
}

}  // namespace

const char* laser_elevations_name(LaserElevations elevations) {
  switch (elevations) {
    case LaserElevations::Blocks: return "blocks";
    case LaserElevations::Uniform: return "uniform";
    case LaserElevations::Uneven: return "uneven";
  }
  return "unknown";
}

namespace {

}  // namespace

SpinningLasers::SpinningLasers(int count, LaserElevations elevations) : lasers_(static_cast<std::size_t>(count)) {
  SplitMix64 rng(stream_key(0, kCalibrationSalt));
  const int block_lasers = count / 2;
  const FieldOfView view = field_of_view(count);
  const double band_density = elevations == LaserElevations::Uneven ? kBandDensity : 1.0;
  for (int i = 0; i < count; ++i) {
    SpinningLaser& laser = lasers_[static_cast<std::size_t>(i)];
    if (elevations == LaserElevations::Blocks) {
      const bool upper = i < block_lasers;
      const double k = static_cast<double>(upper ? i : i - block_lasers) / (block_lasers - 1);
      const double nominal = upper ? kUpperTop + k * (kUpperBottom - kUpperTop)
                                   : kLowerTop + k * (kLowerBottom - kLowerTop);
      laser.elevation = (nominal + rng.uniform(-kElevationWiggle, kElevationWiggle)) * kDegree;
      laser.height = upper ? rng.uniform(kUpperLow, kUpperHigh) : rng.uniform(kLowerLow, kLowerHigh);
    } else {
      const double nominal = head_elevation(i, count, view, band_density);
      laser.elevation = (nominal + rng.uniform(-kElevationWiggle, kElevationWiggle)) * kDegree;
      laser.height = rng.uniform(kHeadLow, kHeadHigh);
    }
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
    : lasers_((check_options(options), options.lasers), options.elevations),
      scene_(options.seed),
      points_(options.points),
      key_(stream_key(options.seed, kShotSalt)),
      noise_(options.noise < 0.0 ? kDefaultRangeNoise : options.noise),
      outlier_share_(options.outlier_share) {
  if (options.mount_height) {
    sensor_z_ = kStreetGroundZ + *options.mount_height;
    output_shift_ = -kStreetGroundZ;
  }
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
  shot.height = sensor_z_ + l.height;
  const StreetRay ray{{0.0, 0.0, shot.height},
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
  for (int laser = 0; laser < lasers_.size(); ++laser)
    for (std::uint64_t column = 0; column < sweep.columns; ++column)
      count += shoot(sweep, laser, column, shot);
  return count;
}

void SpinningScanGenerator::choose_sweep() {
  const double target = static_cast<double>(points_) * (1.0 + kSurplus);
  const double shots = static_cast<double>(lasers_.size());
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
  double z = shot.height + range * shot.direction[2];
  if (output_shift_ != 0) z += output_shift_;  // (the default frame's bytes untouched)
  block.xyz.insert(block.xyz.end(), {range * shot.direction[0], range * shot.direction[1], z});
}

// Moves to the next shot in sensor order; laser_ == lasers_.size() past the last.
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
    if (laser_ >= lasers_.size())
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
