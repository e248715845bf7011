#pragma once
// Local frames of patches (paper §4.2): normal and first principal direction
// from the covariance of a neighbourhood, and their compact quantized form.
// Patches are built in the *decoded* frame, so the decoder sees exactly the
// frame the encoder used and quantization error lands in the height map.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace sspc::engine {

struct LocalFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d t2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();

  Eigen::Vector3d to_local(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {d.dot(t1), d.dot(t2), d.dot(n)};
  }
  Eigen::Vector3d to_global(double u, double v, double h) const {
    return origin + u * t1 + v * t2 + h * n;
  }
};

struct PrincipalAxes {
  Eigen::Vector3d normal;  // smallest-variance direction
  Eigen::Vector3d major;   // largest-variance direction
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  // ascending, per point
  bool valid = false;      // false for fewer than 3 points or a degenerate set
};

// PCA of points `indices` of xyz (3*N interleaved) about their centroid.
PrincipalAxes principal_axes(std::span<const double> xyz,
                             std::span<const std::uint32_t> indices);

// Quantized frame: the normal on a hemi-octahedral grid (sign is irrelevant,
// heights just change sign and the sparse coefficients with them) and the
// in-plane angle of t1 over [0, pi).
struct FrameCode {
  std::uint16_t normal_u = 0;
  std::uint16_t normal_v = 0;
  std::uint16_t angle = 0;
};

class FrameQuantizer {
 public:
  // normal_bits per octahedral axis (grid 2^b by 2^b), angle_bits for t1.
  FrameQuantizer(int normal_bits, int angle_bits);
  int normal_cells() const { return normal_cells_; }
  int angle_steps() const { return angle_steps_; }

  FrameCode quantize(const Eigen::Vector3d& normal,
                     const Eigen::Vector3d& major) const;
  // Axes of the decoded frame; origin is left to the caller.
  LocalFrame decode(const FrameCode& code) const;

 private:
  Eigen::Vector3d decode_normal(std::uint16_t u, std::uint16_t v) const;
  int normal_cells_;
  int angle_steps_;
};

// A tangent direction that depends only on n, continuous enough for our use.
Eigen::Vector3d reference_tangent(const Eigen::Vector3d& n);

}  // namespace sspc::engine
