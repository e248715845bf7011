// principal_axes on clouds with a known normal and major axis, and
// FrameQuantizer: decoded frames are orthonormal and right-handed, within
// the quantization bound of what was coded, and cell centres round-trip.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "engine/geometry/local_frame.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::FrameCode;
using sspc::engine::FrameQuantizer;
using sspc::engine::LocalFrame;
using sspc::engine::principal_axes;
using sspc::engine::PrincipalAxes;
using sspc::test::CloudRng;

constexpr double kDegree = std::numbers::pi / 180;

// Angle between the lines of a and b (sign ignored).
double line_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c));
}

std::vector<std::uint32_t> all_indices(const std::vector<double>& xyz) {
  std::vector<std::uint32_t> idx(xyz.size() / 3);
  std::iota(idx.begin(), idx.end(), 0u);
  return idx;
}

// Largest angle between a normal and its decoded cell centre. The octahedral
// map (u, v) -> sphere stretches lengths by at most sqrt(3) * sqrt(3) / sqrt(2)
// (the (u, v) -> (px, py) rotation shrinks by 1/sqrt(2), lifting onto the
// octahedron grows by sqrt(3), normalising onto the sphere by <= sqrt(3)),
// and a point is at most half a cell diagonal, sqrt(2) / cells, from the
// centre of its cell in (u, v): 3 / cells radians.
double normal_bound(const FrameQuantizer& q) { return 3.0 / q.normal_cells(); }

void check_orthonormal(const LocalFrame& f) {
  CHECK(f.n.norm() == Approx(1).epsilon(1e-12));
  CHECK(f.t1.norm() == Approx(1).epsilon(1e-12));
  CHECK(f.t2.norm() == Approx(1).epsilon(1e-12));
  CHECK(std::abs(f.t1.dot(f.n)) < 1e-12);
  CHECK(std::abs(f.t2.dot(f.n)) < 1e-12);
  CHECK(std::abs(f.t1.dot(f.t2)) < 1e-12);
  CHECK((f.t1.cross(f.t2) - f.n).norm() < 1e-12);  // right-handed
}

}  // namespace

TEST_CASE("principal_axes of a noisy plane recovers its normal", "[geometry][frame]") {
  CloudRng rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d normal = rng.direction();
    const std::vector<double> xyz =
        sspc::test::noisy_disc(400, {rng.uniform(-5, 5), 2, 1}, normal, 1.0, 0.01, rng);
    const PrincipalAxes axes = principal_axes(xyz, all_indices(xyz));
    REQUIRE(axes.valid);
    CHECK(axes.normal.norm() == Approx(1).epsilon(1e-12));
    CHECK(line_angle(axes.normal, normal) < 2 * kDegree);
  }
}

TEST_CASE("principal_axes of an elongated patch finds its long axis", "[geometry][frame]") {
  CloudRng rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const sspc::test::Basis b = sspc::test::basis_around(rng.direction());
    const double angle = rng.uniform(0, std::numbers::pi);
    const Eigen::Vector3d major = std::cos(angle) * b.t1 + std::sin(angle) * b.t2;
    const Eigen::Vector3d minor = b.n.cross(major);
    std::vector<double> xyz;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector2d uv = rng.in_disc(1.0);
      sspc::test::push_point(xyz, uv.x() * major + 0.25 * uv.y() * minor + 0.005 * rng.normal() * b.n);
    }
    const PrincipalAxes axes = principal_axes(xyz, all_indices(xyz));
    REQUIRE(axes.valid);
    CHECK(line_angle(axes.major, major) < 2 * kDegree);
    CHECK(line_angle(axes.normal, b.n) < 2 * kDegree);
    CHECK(std::abs(axes.major.dot(axes.normal)) < 1e-9);
  }
}

TEST_CASE("principal_axes only uses the listed points", "[geometry][frame]") {
  CloudRng rng(43);
  std::vector<double> xyz = sspc::test::noisy_disc(300, {0, 0, 0}, {0, 0, 1}, 1.0, 0.0, rng);
  const std::vector<double> wall = sspc::test::noisy_disc(300, {0, 0, 0}, {1, 0, 0}, 1.0, 0.0, rng);
  xyz.insert(xyz.end(), wall.begin(), wall.end());
  std::vector<std::uint32_t> floor_only(300);
  std::iota(floor_only.begin(), floor_only.end(), 0u);
  std::vector<std::uint32_t> wall_only(300);
  std::iota(wall_only.begin(), wall_only.end(), 300u);
  CHECK(line_angle(principal_axes(xyz, floor_only).normal, Eigen::Vector3d::UnitZ()) < 1e-6);
  CHECK(line_angle(principal_axes(xyz, wall_only).normal, Eigen::Vector3d::UnitX()) < 1e-6);
}

TEST_CASE("principal_axes rejects degenerate neighbourhoods", "[geometry][frame]") {
  const std::vector<double> xyz{0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 5, 5, 5};
  const std::vector<std::uint32_t> two{0, 1};
  CHECK_FALSE(principal_axes(xyz, two).valid);
  const std::vector<std::uint32_t> line{0, 1, 2, 3, 4};
  CHECK_FALSE(principal_axes(xyz, line).valid);
  const std::vector<double> same{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  const std::vector<std::uint32_t> four{0, 1, 2, 3};
  CHECK_FALSE(principal_axes(same, four).valid);
}

TEST_CASE("quantized frames decode within the quantization bound", "[geometry][frame]") {
  CloudRng rng(44);
  for (auto [normal_bits, angle_bits] : {std::pair{4, 3}, std::pair{6, 5}, std::pair{10, 8}}) {
    const FrameQuantizer q(normal_bits, angle_bits);
    REQUIRE(q.normal_cells() == 1 << normal_bits);
    REQUIRE(q.angle_steps() == 1 << angle_bits);
    const double angle_bound = std::numbers::pi / q.angle_steps() / 2 + 1e-9;
    double worst_normal = 0, worst_angle = 0;
    int lower_hemisphere = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      const Eigen::Vector3d n = rng.direction();
      lower_hemisphere += n.z() < 0;
      const sspc::test::Basis b = sspc::test::basis_around(n);
      const double phi = rng.uniform(0, 2 * std::numbers::pi);
      const Eigen::Vector3d major = std::cos(phi) * b.t1 + std::sin(phi) * b.t2;
      const FrameCode code = q.quantize(n, major);
      REQUIRE(code.normal_u < q.normal_cells());
      REQUIRE(code.normal_v < q.normal_cells());
      REQUIRE(code.angle < q.angle_steps());
      const LocalFrame f = q.decode(code);
      check_orthonormal(f);
      // The sign of the normal is folded: compare lines.
      worst_normal = std::max(worst_normal, line_angle(f.n, n));
      // t1 against the coded major axis as seen in the decoded tangent plane.
      const Eigen::Vector3d in_plane = major - major.dot(f.n) * f.n;
      worst_angle = std::max(worst_angle, line_angle(f.t1, in_plane));
      // The opposite normal codes to the same cell.
      const FrameCode flipped = q.quantize(-n, major);
      CHECK(flipped.normal_u == code.normal_u);
      CHECK(flipped.normal_v == code.normal_v);
    }
    INFO("normal bits " << normal_bits << ", angle bits " << angle_bits);
    CHECK(lower_hemisphere > 1500);
    CHECK(worst_normal <= normal_bound(q));
    CHECK(worst_angle <= angle_bound);
    // The bounds are not vacuous: the error is of the order of a cell.
    CHECK(worst_normal > normal_bound(q) / 2);
  }
}

TEST_CASE("decoding then quantizing a frame gives back its code", "[geometry][frame]") {
  const FrameQuantizer q(4, 3);
  for (int u = 0; u < q.normal_cells(); ++u)
    for (int v = 0; v < q.normal_cells(); ++v)
      for (int a = 0; a < q.angle_steps(); ++a) {
        const FrameCode code{static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v),
                             static_cast<std::uint16_t>(a)};
        const LocalFrame f = q.decode(code);
        check_orthonormal(f);
        CHECK(f.n.z() >= 0);
        const FrameCode again = q.quantize(f.n, f.t1);
        REQUIRE(again.normal_u == code.normal_u);
        REQUIRE(again.normal_v == code.normal_v);
        REQUIRE(again.angle == code.angle);
      }
}

TEST_CASE("LocalFrame maps between global and local coordinates", "[geometry][frame]") {
  const FrameQuantizer q(5, 4);
  LocalFrame f = q.decode({7, 20, 3});
  f.origin = {1.5, -2, 0.25};
  const Eigen::Vector3d p(0.3, 0.7, -1.1);
  const Eigen::Vector3d l = f.to_local(p);
  CHECK((f.to_global(l.x(), l.y(), l.z()) - p).norm() < 1e-12);
  CHECK(f.to_local(f.origin).norm() < 1e-15);
}

TEST_CASE("reference_tangent is a unit vector orthogonal to n", "[geometry][frame]") {
  CloudRng rng(45);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d n = rng.direction();
    const Eigen::Vector3d t = sspc::engine::reference_tangent(n);
    REQUIRE(t.norm() == Approx(1).epsilon(1e-12));
    REQUIRE(std::abs(t.dot(n)) < 1e-12);
  }
  for (const Eigen::Vector3d n :
       {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()})
    CHECK(std::abs(sspc::engine::reference_tangent(n).dot(n)) < 1e-15);
}
