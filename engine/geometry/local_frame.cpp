#include "engine/geometry/local_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace sspc::engine {

PrincipalAxes principal_axes(std::span<const double> xyz,
                             std::span<const std::uint32_t> indices) {
  PrincipalAxes axes;
  axes.normal = Eigen::Vector3d::UnitZ();
  axes.major = Eigen::Vector3d::UnitX();
  if (indices.size() < 3) return axes;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) mean += Eigen::Vector3d(&xyz[3 * std::size_t{i}]);
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d d = Eigen::Vector3d(&xyz[3 * std::size_t{i}]) - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  if (solver.info() != Eigen::Success) return axes;
  const Eigen::Vector3d values = solver.eigenvalues();
  if (!(values(2) > 0)) return axes;
  axes.variances = values.cwiseMax(0.0) / static_cast<double>(indices.size());
  axes.normal = solver.eigenvectors().col(0);
  axes.major = solver.eigenvectors().col(2);
  axes.valid = values(1) > 1e-12 * values(2);
  return axes;
}

Eigen::Vector3d reference_tangent(const Eigen::Vector3d& n) {
  // Cross with the world axis least aligned with n.
  const Eigen::Vector3d a = n.cwiseAbs();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) axis = Eigen::Vector3d::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y()) axis = Eigen::Vector3d::UnitZ();
  return axis.cross(n).normalized();
}

FrameQuantizer::FrameQuantizer(int normal_bits, int angle_bits)
    : normal_cells_(1 << std::clamp(normal_bits, 1, 12)),
      angle_steps_(1 << std::clamp(angle_bits, 0, 12)) {}

FrameCode FrameQuantizer::quantize(const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& major) const {
  Eigen::Vector3d n = normal.normalized();
  // One representative of +-n; on the equator the same rule as the
  // integer normal predictor, so that exact predictions match.
  if (n.z() < 0 || (n.z() == 0 && (n.y() < 0 || (n.y() == 0 && n.x() < 0)))) n = -n;
  const double l1 = std::abs(n.x()) + std::abs(n.y()) + n.z();
  const double px = n.x() / l1, py = n.y() / l1;
  // The rotated square maps the hemisphere's octahedron onto [-1,1]^2.
  const double u = px + py, v = px - py;
  auto cell = [&](double c) {
    const int i = static_cast<int>(std::floor((c + 1) * 0.5 * normal_cells_));
    return static_cast<std::uint16_t>(std::clamp(i, 0, normal_cells_ - 1));
  };
  FrameCode code;
  code.normal_u = cell(u);
  code.normal_v = cell(v);
  const Eigen::Vector3d nd = decode_normal(code.normal_u, code.normal_v);
  const Eigen::Vector3d t_ref = reference_tangent(nd);
  const Eigen::Vector3d b_ref = nd.cross(t_ref);
  double angle = std::atan2(major.dot(b_ref), major.dot(t_ref));
  if (angle < 0) angle += std::numbers::pi;
  if (angle >= std::numbers::pi) angle -= std::numbers::pi;
  const int step = static_cast<int>(std::lround(angle / std::numbers::pi * angle_steps_));
  code.angle = static_cast<std::uint16_t>(step % angle_steps_);
  return code;
}

Eigen::Vector3d FrameQuantizer::decode_normal(std::uint16_t iu,
                                              std::uint16_t iv) const {
  const double u = (iu + 0.5) / normal_cells_ * 2 - 1;
  const double v = (iv + 0.5) / normal_cells_ * 2 - 1;
  const double px = 0.5 * (u + v), py = 0.5 * (u - v);
  const double z = std::max(0.0, 1 - std::abs(px) - std::abs(py));
  return Eigen::Vector3d(px, py, z).normalized();
}

LocalFrame FrameQuantizer::decode(const FrameCode& code) const {
  LocalFrame frame;
  frame.n = decode_normal(code.normal_u, code.normal_v);
  const Eigen::Vector3d t_ref = reference_tangent(frame.n);
  const Eigen::Vector3d b_ref = frame.n.cross(t_ref);
  const double angle = std::numbers::pi * code.angle / angle_steps_;
  frame.t1 = std::cos(angle) * t_ref + std::sin(angle) * b_ref;
  frame.t2 = frame.n.cross(frame.t1);
  return frame;
}

}  // namespace sspc::engine
