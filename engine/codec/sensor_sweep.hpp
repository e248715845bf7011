#pragma once
// Direct points of a spinning sensor's scan (one LiDAR frame in the sensor's
// own coordinates), coded as sweeps around the sensor instead of cells of
// the direct lattice. Such a scan is a few dozen rings of points at a
// regular azimuth pitch; on a lattice each point costs the bits of its
// position along the ring, here only its range does: the ring and the
// pitch predict the direction.
//
// A point is held as integers around the sensor's position o, in the
// sensor's frame (its spin axis tilted from z by a rotation, none for a
// sensor that stands upright): its range index k (range
// k·s, s the direct step) and its azimuth and elevation in units of
// 2π/2^32. Each is quantized so that the point moves by at most s/2 along
// the ray and s/2 across it each way, so by at most s·√3/2, the direct
// lattice's own bound; the encoder checks every point against the direct
// error besides, and declines the whole set when one misses. Everything the
// decoder predicts from is an integer: encoder and decoder cannot drift.
// The bit layout is pinned in docs/format.md ("direct stream").
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// Smaller sets are left to the lattice: too few to learn the sweep from.
inline constexpr std::size_t kMinSweepPoints = 64;
// Decoded range indices and angles stay within these (a hostile stream
// cannot push the arithmetic past them).
inline constexpr std::int64_t kMaxSweepRange = std::int64_t{1} << 31;
inline constexpr std::int64_t kMaxSweepAngle = std::int64_t{1} << 40;

// Where the sensor is and how its spin axis leans: the frame its sweeps
// are coded in. The axis is Ry(tilt[1])·Rx(tilt[0]) applied to z (a turn
// about x, then about y); a turn about the axis itself is the azimuth's.
struct SensorPose {
  std::array<double, 3> origin{};
  std::array<double, 2> tilt{};  // radians
  bool tilted() const { return tilt[0] != 0 || tilt[1] != 0; }
};
// A decoded pose stays within these (a hostile stream cannot push the
// arithmetic past them): metres from the file's origin, radians of tilt.
inline constexpr double kMaxSweepOrigin = 1e15;
inline constexpr double kMaxSweepTilt = 1.5707963267948966;  // a quarter turn

// The sensor's frame: directions into it and back.
class SweepFrame {
 public:
  explicit SweepFrame(const SensorPose& pose);
  void to_sensor(const double* world, double* sensor) const;
  void to_world(const double* sensor, double* world) const;
  const SensorPose& pose() const { return pose_; }

 private:
  SensorPose pose_;
  std::array<std::array<double, 3>, 3> rotation_{};  // rows: sensor to world
};

struct SweepPosition {
  std::int64_t range = 0;      // k: the range is k·step
  std::int64_t azimuth = 0;    // 2π/2^32 units, from +x toward +y
  std::int64_t elevation = 0;  // 2π/2^32 units, from the xy plane toward +z
};

// The angular quantum at range index k: the largest multiple of the unit
// that is at most 1/(k + 1) radians, so an angle rounded to it moves the
// point by at most half a step across the ray.
std::int64_t sweep_angle_step(std::int64_t range);

// Where the decoder puts a position.
void sweep_point(const SweepFrame& frame, double step, const SweepPosition& s, double* out);

// How a sweep is tried: the error every input point must keep, the bytes
// the encoder's whole stream must stay under, and the elevation bins
// (degrees) the rings are told apart at (0 for each of the encoder's own).
struct SweepTrial {
  double max_error = 0;
  std::size_t budget = SIZE_MAX;
  double bin_degrees = 0;
};

struct SweepResult {
  std::size_t count = 0;   // points coded, 0 when declined
  double bin_degrees = 0;  // the bin width it used
};

// A set's points as the sweep coder sees them from one pose (range in
// steps, angles in units), in azimuth order: the order every elevation bin
// width starts from. A trial of the whole set and of the far points of each
// of its splits share one conversion and one sort; a subset keeps the
// set's order, which is the order of its own points.
class SweepPoints {
 public:
  // `xyz` (x, y, z triples) must outlive the set and its subsets.
  SweepPoints(std::span<const double> xyz, const SensorPose& pose, double step);
  // The points i with keep[i], one flag per point of `xyz`.
  SweepPoints subset(const std::vector<bool>& keep) const;

  struct Polar {
    double range, azimuth, elevation;
    std::size_t index;  // into xyz
  };
  std::span<const double> xyz() const { return xyz_; }
  const SensorPose& pose() const { return pose_; }
  double step() const { return step_; }
  // Whether a sweep can be tried at all: a step, a pose the decoder
  // accepts, enough points.
  bool codable() const;
  const std::vector<Polar>& by_azimuth() const { return by_azimuth_; }

 private:
  SweepPoints(std::span<const double> xyz, const SensorPose& pose, double step, std::vector<Polar> by_azimuth)
      : xyz_(xyz), pose_(pose), step_(step), by_azimuth_(std::move(by_azimuth)) {}
  std::span<const double> xyz_;
  SensorPose pose_;
  double step_;
  std::vector<Polar> by_azimuth_;
};

// Codes `points` as sweeps around their pose into `encoder`, in an order of
// its own, when every point then lies within `trial.max_error` of a decoded
// one and the stream stays under the budget, and returns how many points it
// coded (a point that near the last one coded is left out). Otherwise, and
// for fewer than kMinSweepPoints points, returns a count of 0 and leaves
// `encoder` as it was. A set that is no sensor's frame costs a sort and the
// part of a trial the budget allows.
// The body starts with the pose's origin, and its tilt when it is tilted:
// the decoder is told which (decode_sensor_sweep's `tilted`).
SweepResult encode_sensor_sweep(RangeEncoder& encoder, const SweepPoints& points, const SweepTrial& trial);
// The same of `xyz` (x, y, z triples) around `pose`.
SweepResult encode_sensor_sweep(RangeEncoder& encoder, std::span<const double> xyz, const SensorPose& pose,
                                double step, const SweepTrial& trial);

// Exactly `count` points, in coded order (not clamped to any region).
// Corrupted, naming the decoder's context, on an origin or tilt not finite
// or out of bounds, or a range or angle out of bounds. `tilted`: the body
// holds a tilt after the origin.
std::vector<double> decode_sensor_sweep(RangeDecoder& decoder, std::size_t count, double step, bool tilted);

}  // namespace sspc::engine
