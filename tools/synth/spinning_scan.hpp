#pragma once
// The `lidar` synthetic cloud: one frame of a spinning LiDAR on a car in
// the street of street_scene.hpp. By default a 64-laser one (an HDL-64E as
// in the KITTI dataset) in the sensor's own frame: the sensor at the
// origin, x forward, y left, z up, metres. Options give 16, 32 or 128
// lasers, evenly or unevenly spread elevations, and a sensor mounted at a
// chosen height over the road with the origin on the road below it.
//
// Each laser fires once per column of the sweep; the columns split the turn
// evenly. Points come out as a sensor writes them, laser by laser from the
// top one down, each sweeping from behind the car over its left, its front
// and its right. A shot that meets nothing within kLidarMaxRange (the sky,
// the far street) gives no return, and a share of the others drops out, the
// more so on glass, paint and leaves. The range is noisy along the beam; a
// small share of returns are spurious, somewhere in front of the surface.
//
// Exactly `points` points come out: the column count is the smallest that
// makes the frame hold at least that many returns (counted in a pass that
// stores nothing), and the surplus is dropped evenly along the order. Every
// decision is a function of (seed, laser, column), so the output is
// bit-identical whatever the block size and on every machine, and memory
// does not depend on the count.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "io/point_block.hpp"
#include "tools/synth/range_scan.hpp"
#include "tools/synth/street_scene.hpp"

namespace sspc::tools {

inline constexpr int kSpinningLasers = 64;  // the default laser count
inline constexpr double kLidarMaxRange = 80.0;      // metres
inline constexpr double kDefaultRangeNoise = 0.02;  // sigma, metres, as an HDL-64E's
inline constexpr double kMaxRangeNoise = 0.25;
inline constexpr double kSpacingReference = 10.0;  // range spacing() is quoted at, metres

// How the lasers' elevations are spread. Blocks: the HDL-64E's two blocks
// (+2..-8.3 and -8.8..-24.8 degrees, the upper one mounted higher), each
// with half the lasers. Uniform: one head, evenly over the sensor's field
// of view. Uneven: one head, three times denser within -8..+2 degrees than
// outside, as sensors that look mostly at the horizon are.
enum class LaserElevations { Blocks, Uniform, Uneven };

inline constexpr double kMinMountHeight = 0.3, kMaxMountHeight = 10.0;  // metres

struct SpinningScanOptions {
  std::uint64_t points = 0;  // exactly this many come out, in [1, kMaxScanPoints]
  std::uint64_t seed = 1;
  double noise = -1;              // range sigma, metres; negative: kDefaultRangeNoise
  double outlier_share = 0.0005;  // spurious returns, in [0, 0.5]
  int lasers = kSpinningLasers;   // 16, 32, 64 or 128
  LaserElevations elevations = LaserElevations::Blocks;
  // The sensor this high over the road, the origin on the road below it;
  // none: the sensor's own frame, the road at kStreetGroundZ.
  std::optional<double> mount_height;
};

// One laser's calibration. The beam leaves from (0, 0, height) at
// `elevation` above the horizontal: seen from the origin a ring therefore
// sits a little higher near the sensor than far away, as in calibrated data.
struct SpinningLaser {
  double elevation = 0;  // radians
  double height = 0;     // metres above the origin
  double lead = 0;       // firing moment within a column, in pitches, |lead| <= 0.3
  double cos_elevation = 1, sin_elevation = 0;
};

// The sensor's lasers, top (index 0) to bottom. The default, 64 in blocks:
// an upper block of 32 over +2..-8.3 degrees mounted higher, a lower block
// of 32 over -8.8..-24.8. The calibration is the same for every seed, as
// one sensor has one calibration file.
class SpinningLasers {
 public:
  SpinningLasers(int count = kSpinningLasers, LaserElevations elevations = LaserElevations::Blocks);

  const SpinningLaser& operator[](int laser) const { return lasers_[static_cast<std::size_t>(laser)]; }
  int size() const { return static_cast<int>(lasers_.size()); }
  double highest() const;  // largest height of a beam's origin

 private:
  std::vector<SpinningLaser> lasers_;
};

// The elevations' name on the command line (blocks, uniform, uneven).
const char* laser_elevations_name(LaserElevations elevations);

class SpinningScanGenerator {
 public:
  // Throws sspc::Error(InvalidArgument) for options out of range.
  explicit SpinningScanGenerator(const SpinningScanOptions& options);

  // Replaces the contents of `block` with the next up to `max_points`
  // points (no normals); returns how many, 0 once all were produced.
  std::size_t next(io::PointBlock& block, std::size_t max_points);

  std::uint64_t points() const { return points_; }
  std::uint64_t emitted() const { return emitted_; }
  double noise() const { return noise_; }
  // Distance between neighbouring shots of a ring kSpacingReference metres
  // away: the azimuth pitch times 10 m. Representative only; the spacing
  // along a ring grows with range, and rings are farther apart than that.
  double spacing() const { return sweep_.pitch * kSpacingReference; }
  std::uint64_t columns() const { return sweep_.columns; }
  double azimuth_pitch() const { return sweep_.pitch; }  // radians
  double max_range() const { return kLidarMaxRange; }
  // Returns in the frame before the surplus is dropped (>= points()).
  std::uint64_t candidates() const { return candidates_; }
  const SpinningLasers& lasers() const { return lasers_; }
  const StreetScene& scene() const { return scene_; }
  // Where the sensor is in the output's coordinates (the lasers' heights
  // are above it), and where the road is.
  double sensor_z() const { return sensor_z_ + output_shift_; }
  double ground_z() const { return kStreetGroundZ + output_shift_; }

 private:
  struct Sweep {
    std::uint64_t columns = 1;
    double pitch = 0;   // radians between columns
    double jitter = 0;  // largest per-shot azimuth error, radians

    static Sweep of(std::uint64_t columns);
  };
  struct Shot;

  bool shoot(const Sweep& sweep, int laser, std::uint64_t column, Shot& shot) const;
  std::uint64_t count_returns(const Sweep& sweep) const;
  void choose_sweep();
  void emit(Shot& shot, io::PointBlock& block) const;
  void advance();

  SpinningLasers lasers_;
  StreetScene scene_;
  std::uint64_t points_;
  std::uint64_t key_;
  double noise_;
  double outlier_share_;
  double sensor_z_ = 0;      // in the scene, whose road is at kStreetGroundZ
  double output_shift_ = 0;  // added to every z written
  Sweep sweep_;
  std::uint64_t candidates_ = 0;
  // Walk state: the next shot, and the even-thinning accumulator.
  int laser_ = 0;
  std::uint64_t column_ = 0;
  std::uint64_t thinning_ = 0;
  std::uint64_t emitted_ = 0;
};

}  // namespace sspc::tools
