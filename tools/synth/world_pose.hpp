#pragma once
// A rigid motion that carries a synthetic frame from the sensor's
// coordinates into a world's: rotated by yaw (about z), pitch (about y) and
// roll (about x), applied roll first, then moved by (x, y, z). A LiDAR
// frame registered into a map looks like this, its sensor wherever the car
// was and tilted as the car was.
#include <array>
#include <string>

#include "io/point_block.hpp"

namespace sspc::tools {

inline constexpr double kMaxPoseOffset = 1e7;  // metres, each axis
inline constexpr double kMaxPoseAngle = 3.2;   // radians, each angle (a little past pi)

class WorldPose {
 public:
  // "x,y,z" or "x,y,z,yaw,pitch,roll" (metres, radians). Throws
  // sspc::Error(InvalidArgument) naming `what` for anything else.
  static WorldPose parse(const std::string& text, const std::string& what);

  WorldPose(const std::array<double, 3>& offset, double yaw, double pitch, double roll);

  void apply(io::PointBlock& block) const;
  const std::array<double, 3>& offset() const { return offset_; }
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  double roll() const { return roll_; }

 private:
  std::array<double, 3> offset_;
  double yaw_, pitch_, roll_;
  std::array<std::array<double, 3>, 3> rotation_{};  // rows
};

}  // namespace sspc::tools
