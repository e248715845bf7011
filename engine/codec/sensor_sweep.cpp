#include "engine/codec/sensor_sweep.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "engine/coding/integer_models.hpp"

namespace sspc::engine {

namespace {

constexpr double kAngleUnit = 2 * std::numbers::pi / 4294967296.0;
// floor(2^32 / 2π): units in one radian, rounded down so a step never
// exceeds the angle it stands for.
constexpr std::int64_t kUnitsPerRadian = 683565275;
constexpr std::int64_t kMaxPitch = (std::int64_t{1} << 32) - 1;
// Rings come apart in the elevation order at one of these bin widths
// (degrees); the encoder keeps whichever codes smallest. The first is tried
// alone: when it does not beat the budget the others are not tried.
constexpr std::array<double, 3> kElevationBins = {0.2, 0.1, 0.4};
// Contexts: the size of the last range change, the azimuth pitches just
// taken and the octave of the range (far points lie farther apart).
constexpr int kDeltaClasses = 6;
constexpr int kPitchClasses = 4;
constexpr int kRangeOctaves = 6;

int range_octave(std::int64_t range) {
  return std::clamp(static_cast<int>(std::bit_width(static_cast<std::uint64_t>(range))) - 6, 0, kRangeOctaves - 1);
}
int pitch_class(std::uint32_t pitches) { return static_cast<int>(std::min<std::uint32_t>(pitches, kPitchClasses - 1)); }

// What one point adds to the stream.
struct SweepSymbols {
  bool starts_run = true;
  std::uint32_t pitches = 0;    // whole azimuth pitches from the previous point
  std::int64_t range = 0;       // from the previous point (a run start: the previous run's start)
  std::int64_t azimuth = 0;     // in angle steps, after the pitches
  std::int64_t elevation = 0;   // in angle steps
};

// What both sides predict from: only integers.
struct SweepState {
  std::int64_t pitch = 0;
  bool first = true;
  SweepPosition previous, run_start;
  std::int64_t last_range_delta = 0;
  std::uint32_t last_pitches = 1;

  int delta_class() const {
    const auto magnitude = static_cast<std::uint64_t>(std::abs(last_range_delta));
    return std::min(static_cast<int>(std::bit_width(magnitude)), kDeltaClasses - 1);
  }

  // The position the symbols lead to, or nothing when it leaves the bounds.
  std::optional<SweepPosition> next(const SweepSymbols& s) const {
    const SweepPosition& from = s.starts_run ? run_start : previous;
    SweepPosition p;
    p.range = from.range + s.range;
    if (p.range < 0 || p.range > kMaxSweepRange) return std::nullopt;
    const std::int64_t t = sweep_angle_step(p.range);
    std::int64_t azimuth = from.azimuth;
    if (!s.starts_run) {
      if (pitch > 0 && s.pitches > kMaxSweepAngle / pitch) return std::nullopt;
      azimuth += static_cast<std::int64_t>(s.pitches) * pitch;
    }
    p.azimuth = azimuth + s.azimuth * t;
    p.elevation = from.elevation + s.elevation * t;
    if (std::abs(p.azimuth) > kMaxSweepAngle || std::abs(p.elevation) > kMaxSweepAngle) return std::nullopt;
    return p;
  }

  void advance(const SweepSymbols& s, const SweepPosition& p) {
    if (s.starts_run) {
      run_start = p;
      last_range_delta = 0;
      last_pitches = 1;
    } else {
      last_range_delta = s.range;
      last_pitches = s.pitches;
    }
    previous = p;
    first = false;
  }
};

struct SweepModels {
  std::array<BitModel, 2> starts;
  SignedIntModel start_range, start_azimuth, start_elevation;
  std::array<std::array<UnsignedIntModel, kRangeOctaves>, kPitchClasses> pitches;
  std::array<std::array<std::array<SignedIntModel, kRangeOctaves>, kPitchClasses>, kDeltaClasses> range;
  std::array<SignedIntModel, kPitchClasses> azimuth, elevation;
  bool last_started = true;

  // Mirrors encode and decode: `dec` null encodes `s`, otherwise fills it.
  void code(RangeEncoder* enc, RangeDecoder* dec, const SweepState& state, SweepSymbols& s) {
    auto bit = [&](bool b, BitModel& m) { return enc ? (enc->encode(b, m), b) : dec->decode(m); };
    auto sint = [&](std::int64_t v, SignedIntModel& m) { return enc ? (m.encode(*enc, v), v) : m.decode(*dec); };
    auto uint = [&](std::uint32_t v, UnsignedIntModel& m) { return enc ? (m.encode(*enc, v), v) : m.decode(*dec); };
    s.starts_run = state.first || bit(s.starts_run, starts[last_started]);
    last_started = s.starts_run;
    if (s.starts_run) {
      s.range = sint(s.range, start_range);
      s.azimuth = sint(s.azimuth, start_azimuth);
      s.elevation = sint(s.elevation, start_elevation);
      return;
    }
    const int octave = range_octave(state.previous.range);
    s.pitches = uint(s.pitches, pitches[pitch_class(state.last_pitches)][octave]);
    const int taken = pitch_class(s.pitches);
    s.range = sint(s.range, range[state.delta_class()][taken][octave]);
    s.azimuth = sint(s.azimuth, azimuth[taken]);
    s.elevation = sint(s.elevation, elevation[taken]);
  }
};

using PolarPoint = SweepPoints::Polar;

// Whether a before b in the order every bin width starts from.
bool before_in_azimuth(const PolarPoint& a, const PolarPoint& b) {
  if (a.azimuth != b.azimuth) return a.azimuth < b.azimuth;
  if (a.range != b.range) return a.range < b.range;
  return a.index < b.index;
}

// Rings in the order of elevation bins, each by azimuth; a bin change
// starts a run. The points come in azimuth order, so sorting them by bin
// alone, keeping that order within a bin (by counting), gives the order of
// (bin, azimuth, range, index), which is a total order: the one a sort by
// all four keys gives, at the cost of two passes.
std::vector<bool> order_in_bins(const std::vector<PolarPoint>& by_azimuth, double bin_degrees,
                                std::vector<PolarPoint>& points) {
  const double width = bin_degrees * std::numbers::pi / 180 / kAngleUnit;
  auto bin = [&](const PolarPoint& p) { return std::floor(p.elevation / width); };
  std::vector<double> bins(by_azimuth.size());
  double lowest = 0, highest = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    bins[i] = bin(by_azimuth[i]);
    lowest = i == 0 ? bins[i] : std::min(lowest, bins[i]);
    highest = i == 0 ? bins[i] : std::max(highest, bins[i]);
  }
  // Elevations span a half turn: a few thousand bins at the widths tried.
  // Wider spans (bins of a caller's width too fine to count) sort instead.
  constexpr double kMostCountedBins = 1 << 20;
  points.resize(by_azimuth.size());
  if (highest - lowest < kMostCountedBins) {
    std::vector<std::size_t> first(static_cast<std::size_t>(highest - lowest) + 2, 0);
    for (const double b : bins) ++first[static_cast<std::size_t>(b - lowest) + 1];
    for (std::size_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
    for (std::size_t i = 0; i < bins.size(); ++i) points[first[static_cast<std::size_t>(bins[i] - lowest)]++] = by_azimuth[i];
  } else {
    points = by_azimuth;
    std::stable_sort(points.begin(), points.end(), [&](const PolarPoint& a, const PolarPoint& b) { return bin(a) < bin(b); });
  }
  std::vector<bool> starts(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) starts[i] = i == 0 || bin(points[i]) != bin(points[i - 1]);
  return starts;
}

// The typical azimuth advance between neighbours of one run.
std::int64_t estimate_pitch(const std::vector<PolarPoint>& points, const std::vector<bool>& starts) {
  std::vector<double> advances;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (!starts[i] && points[i].azimuth > points[i - 1].azimuth)
      advances.push_back(points[i].azimuth - points[i - 1].azimuth);
  if (advances.empty()) return 0;
  auto mid = advances.begin() + static_cast<std::ptrdiff_t>(advances.size() / 2);
  std::nth_element(advances.begin(), mid, advances.end());
  return std::clamp<std::int64_t>(std::llround(*mid), 0, kMaxPitch);
}

std::optional<std::int64_t> rounded(double v) {
  if (!(std::abs(v) < 4294967296.0)) return std::nullopt;  // the models' reach (and not NaN)
  return std::llround(v);
}

// The symbols that bring the state nearest to the point.
std::optional<SweepSymbols> symbols_for(const SweepState& state, const PolarPoint& p, bool starts_run) {
  SweepSymbols s;
  s.starts_run = starts_run;
  const SweepPosition& from = starts_run ? state.run_start : state.previous;
  const auto range = rounded(p.range);
  if (!range || *range > kMaxSweepRange) return std::nullopt;
  s.range = *range - from.range;
  const double t = static_cast<double>(sweep_angle_step(*range));
  double azimuth = static_cast<double>(from.azimuth);
  if (!starts_run && state.pitch > 0) {
    const auto pitches = rounded((p.azimuth - azimuth) / static_cast<double>(state.pitch));
    if (!pitches) return std::nullopt;
    s.pitches = static_cast<std::uint32_t>(std::max<std::int64_t>(0, *pitches));
    azimuth += static_cast<double>(s.pitches) * static_cast<double>(state.pitch);
  }
  const auto a = rounded((p.azimuth - azimuth) / t);
  const auto e = rounded((p.elevation - static_cast<double>(from.elevation)) / t);
  if (!a || !e) return std::nullopt;
  s.azimuth = *a;
  s.elevation = *e;
  return s;
}

void write_double(RangeEncoder& e, double v) { e.encode_raw_bits(std::bit_cast<std::uint64_t>(v), 64); }

// A point within this share of the direct error of the last point coded is
// left out: that point stands for it, as a lattice cell does for the points
// it holds.
constexpr double kCoverShare = 1.0;

struct OrderedStream {
  RangeEncoder encoder;
  std::size_t count = 0;  // points coded
  std::size_t bytes = 0;  // of the whole stream once finished
};

double squared_distance(const double* a, const double* b) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (a[k] - b[k]) * (a[k] - b[k]);
  return d2;
}

// One ordering's stream, or nothing when a point would miss max_error or
// the stream reaches `budget` bytes.
std::optional<OrderedStream> encode_ordered(RangeEncoder encoder, std::span<const double> xyz,
                                            const std::vector<PolarPoint>& points, const std::vector<bool>& starts,
                                            const SweepFrame& frame, double step, double max_error,
                                            std::size_t budget) {
  SweepState state;
  state.pitch = estimate_pitch(points, starts);
  for (const double o : frame.pose().origin) write_double(encoder, o);
  if (frame.pose().tilted())
    for (const double t : frame.pose().tilt) write_double(encoder, t);
  encoder.encode_raw_bits(static_cast<std::uint64_t>(state.pitch), 32);
  SweepModels models;
  const double limit = max_error * max_error;
  const double cover = kCoverShare * kCoverShare * limit;
  std::size_t count = 0;
  bool run_pending = true;
  double last[3] = {};
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((i & 255) == 0 && encoder.emitted_bytes() >= budget) return std::nullopt;
    run_pending = run_pending || starts[i];
    const double* original = &xyz[3 * points[i].index];
    if (count > 0 && squared_distance(original, last) <= cover) continue;
    const auto s = symbols_for(state, points[i], run_pending || state.first);
    if (!s) return std::nullopt;
    const auto p = state.next(*s);
    if (!p) return std::nullopt;
    sweep_point(frame, step, *p, last);
    if (!(squared_distance(last, original) <= limit)) return std::nullopt;
    SweepSymbols coded = *s;
    models.code(&encoder, nullptr, state, coded);
    state.advance(*s, *p);
    run_pending = false;
    ++count;
  }
  const std::size_t bytes = RangeEncoder(encoder).finish().size();
  if (bytes >= budget) return std::nullopt;
  return OrderedStream{std::move(encoder), count, bytes};
}

// What the decoder accepts (an upright pose's origin need only be finite).
bool within_bounds(const SensorPose& pose) {
  for (const double o : pose.origin)
    if (!std::isfinite(o) || (pose.tilted() && !(std::abs(o) <= kMaxSweepOrigin))) return false;
  for (const double t : pose.tilt)
    if (!(std::abs(t) <= kMaxSweepTilt)) return false;
  return true;
}

double read_double(RangeDecoder& d) { return std::bit_cast<double>(d.decode_raw_bits(64)); }

}  // namespace

std::int64_t sweep_angle_step(std::int64_t range) { return std::max<std::int64_t>(1, kUnitsPerRadian / (range + 1)); }

SweepFrame::SweepFrame(const SensorPose& pose) : pose_(pose) {
  const double ca = std::cos(pose.tilt[0]), sa = std::sin(pose.tilt[0]);
  const double cb = std::cos(pose.tilt[1]), sb = std::sin(pose.tilt[1]);
  // Ry(b)·Rx(a).
  rotation_ = {{{cb, sb * sa, sb * ca}, {0, ca, -sa}, {-sb, cb * sa, cb * ca}}};
}

// An upright sensor's frame is the file's: nothing is computed, so its
// points come out bit for bit as before tilts were coded.
void SweepFrame::to_sensor(const double* world, double* sensor) const {
  if (!pose_.tilted()) {
    if (sensor != world) std::copy(world, world + 3, sensor);
    return;
  }
  const double w[3] = {world[0], world[1], world[2]};
  for (int c = 0; c < 3; ++c) sensor[c] = rotation_[0][c] * w[0] + rotation_[1][c] * w[1] + rotation_[2][c] * w[2];
}

void SweepFrame::to_world(const double* sensor, double* world) const {
  if (!pose_.tilted()) {
    if (sensor != world) std::copy(sensor, sensor + 3, world);
    return;
  }
  const double q[3] = {sensor[0], sensor[1], sensor[2]};
  for (int r = 0; r < 3; ++r) world[r] = rotation_[r][0] * q[0] + rotation_[r][1] * q[1] + rotation_[r][2] * q[2];
}

void sweep_point(const SweepFrame& frame, double step, const SweepPosition& s, double* out) {
  const double r = static_cast<double>(s.range) * step;
  const double azimuth = static_cast<double>(s.azimuth) * kAngleUnit;
  const double elevation = static_cast<double>(s.elevation) * kAngleUnit;
  const double horizontal = r * std::cos(elevation);
  double d[3] = {horizontal * std::cos(azimuth), horizontal * std::sin(azimuth), r * std::sin(elevation)};
  frame.to_world(d, d);
  const std::array<double, 3>& origin = frame.pose().origin;
  out[0] = origin[0] + d[0];
  out[1] = origin[1] + d[1];
  out[2] = origin[2] + d[2];
}

SweepPoints::SweepPoints(std::span<const double> xyz, const SensorPose& pose, double step)
    : xyz_(xyz), pose_(pose), step_(step) {
  if (!codable()) return;
  const SweepFrame frame(pose);
  by_azimuth_.resize(xyz.size() / 3);
  for (std::size_t i = 0; i < by_azimuth_.size(); ++i) {
    double d[3] = {xyz[3 * i] - pose.origin[0], xyz[3 * i + 1] - pose.origin[1], xyz[3 * i + 2] - pose.origin[2]};
    frame.to_sensor(d, d);
    const double dx = d[0], dy = d[1], dz = d[2];
    const double horizontal = std::hypot(dx, dy);
    by_azimuth_[i] = {std::hypot(horizontal, dz) / step, std::atan2(dy, dx) / kAngleUnit,
                      std::atan2(dz, horizontal) / kAngleUnit, i};
  }
  std::sort(by_azimuth_.begin(), by_azimuth_.end(), before_in_azimuth);
}

SweepPoints SweepPoints::subset(const std::vector<bool>& keep) const {
  std::vector<Polar> kept;
  for (const Polar& p : by_azimuth_)
    if (keep[p.index]) kept.push_back(p);
  return SweepPoints(xyz_, pose_, step_, std::move(kept));
}

bool SweepPoints::codable() const {
  return xyz_.size() / 3 >= kMinSweepPoints && step_ > 0 && within_bounds(pose_);
}

SweepResult encode_sensor_sweep(RangeEncoder& encoder, const SweepPoints& points, const SweepTrial& trial) {
  if (!points.codable() || points.by_azimuth().size() < kMinSweepPoints) return {};
  const SweepFrame frame(points.pose());
  const std::span<const double> bins =
      trial.bin_degrees > 0 ? std::span<const double>(&trial.bin_degrees, 1) : std::span<const double>(kElevationBins);
  std::optional<OrderedStream> best;
  double best_bin = 0;
  std::size_t budget = trial.budget;
  std::vector<PolarPoint> ordered;
  for (const double bin : bins) {
    const std::vector<bool> starts = order_in_bins(points.by_azimuth(), bin, ordered);
    auto stream = encode_ordered(encoder, points.xyz(), ordered, starts, frame, points.step(), trial.max_error, budget);
    if (!stream) {
      if (!best) return {};  // the first width decides whether the set is a sensor's frame at all
      continue;
    }
    // Each later width must beat the best so far, and stops once it cannot.
    budget = stream->bytes;
    best = std::move(stream);
    best_bin = bin;
  }
  encoder = std::move(best->encoder);
  return {best->count, best_bin};
}

SweepResult encode_sensor_sweep(RangeEncoder& encoder, std::span<const double> xyz, const SensorPose& pose,
                                double step, const SweepTrial& trial) {
  return encode_sensor_sweep(encoder, SweepPoints(xyz, pose, step), trial);
}

std::vector<double> decode_sensor_sweep(RangeDecoder& decoder, std::size_t count, double step, bool tilted) {
  SensorPose pose;
  for (double& o : pose.origin) {
    o = read_double(decoder);
    if (!std::isfinite(o)) decoder.fail("sweep origin is not finite");
    // (Before tilts the origin had only to be finite; a tilted pose's is bounded.)
    if (tilted && !(std::abs(o) <= kMaxSweepOrigin)) decoder.fail("sweep origin beyond 1e15");
  }
  if (tilted) {
    for (double& t : pose.tilt) {
      t = read_double(decoder);
      if (!(std::abs(t) <= kMaxSweepTilt)) decoder.fail("sweep tilt is not finite or beyond a quarter turn");
    }
    if (!pose.tilted()) decoder.fail("a tilted sweep's tilt is zero");
  }
  const SweepFrame frame(pose);
  SweepState state;
  state.pitch = static_cast<std::int64_t>(decoder.decode_raw_bits(32));
  SweepModels models;
  std::vector<double> xyz;
  xyz.reserve(3 * std::min<std::size_t>(count, std::size_t{1} << 20));
  for (std::size_t i = 0; i < count; ++i) {
    SweepSymbols s;
    models.code(nullptr, &decoder, state, s);
    const auto p = state.next(s);
    if (!p) decoder.fail("sweep point " + std::to_string(i) + " out of bounds");
    state.advance(s, *p);
    double out[3];
    sweep_point(frame, step, *p, out);
    xyz.insert(xyz.end(), {out[0], out[1], out[2]});
    if ((i & 1023) == 0 && decoder.overrun()) decoder.fail("sweep stream ends early");
  }
  if (decoder.overrun()) decoder.fail("sweep stream ends early");
  return xyz;
}

}  // namespace sspc::engine
