#include "tools/synth/world_pose.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "error/error.hpp"
#include "tools/synth/portable_math.hpp"

namespace sspc::tools {

namespace {

std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string field = text.substr(at, comma - at);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || errno != 0 || !std::isfinite(v))
      throw Error(ErrorCode::InvalidArgument, what + ": '" + field + "' in '" + text + "' is not a number");
    values.push_back(v);
    at = comma + 1;
  }
  return values;
}

// (cos, sin) of an angle; exact for 0, so a pose without angles only moves.
std::array<double, 2> turn(double angle) {
  if (angle == 0) return {1.0, 0.0};
  return {portable_cos(angle), portable_sin(angle)};
}

}  // namespace

WorldPose WorldPose::parse(const std::string& text, const std::string& what) {
  const std::vector<double> v = parse_numbers(text, what);
  if (v.size() != 3 && v.size() != 6)
    throw Error(ErrorCode::InvalidArgument, what + ": '" + text + "' is not x,y,z or x,y,z,yaw,pitch,roll");
  for (int a = 0; a < 3; ++a)
    if (std::abs(v[a]) > kMaxPoseOffset)
      throw Error(ErrorCode::InvalidArgument, what + ": offset " + std::to_string(v[a]) + " beyond 1e7 m");
  for (std::size_t a = 3; a < v.size(); ++a)
    if (std::abs(v[a]) > kMaxPoseAngle)
      throw Error(ErrorCode::InvalidArgument, what + ": angle " + std::to_string(v[a]) + " beyond 3.2 rad");
  if (v.size() == 3) return WorldPose({v[0], v[1], v[2]}, 0, 0, 0);
  return WorldPose({v[0], v[1], v[2]}, v[3], v[4], v[5]);
}

WorldPose::WorldPose(const std::array<double, 3>& offset, double yaw, double pitch, double roll)
    : offset_(offset), yaw_(yaw), pitch_(pitch), roll_(roll) {
  const auto [cy, sy] = turn(yaw);
  const auto [cp, sp] = turn(pitch);
  const auto [cr, sr] = turn(roll);
  // Rz(yaw) · Ry(pitch) · Rx(roll).
  rotation_ = {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                {-sp, cp * sr, cp * cr}}};
}

void WorldPose::apply(io::PointBlock& block) const {
  for (std::size_t i = 0; i + 2 < block.xyz.size(); i += 3) {
    const double p[3] = {block.xyz[i], block.xyz[i + 1], block.xyz[i + 2]};
    for (int r = 0; r < 3; ++r) {
      const auto& row = rotation_[static_cast<std::size_t>(r)];
      block.xyz[i + static_cast<std::size_t>(r)] = offset_[static_cast<std::size_t>(r)] +
                                                    (row[0] * p[0] + row[1] * p[1] + row[2] * p[2]);
    }
  }
}

}  // namespace sspc::tools
