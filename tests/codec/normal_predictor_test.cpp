#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "engine/codec/normal_predictor.hpp"
#include <Eigen/Geometry>

#include "engine/geometry/local_frame.hpp"

using sspc::engine::FrameQuantizer;
using sspc::engine::predict_normal_cells;
using sspc::engine::SeedRecord;

namespace {

// Seeds on the integer plane through `origin` spanned by a and b.
std::vector<SeedRecord> plane_of_seeds(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::vector<SeedRecord> records;
  const Eigen::Vector3d origin(400, 400, 400);
  for (int j = -4; j <= 4; ++j)
    for (int i = -4; i <= 4; ++i) {
      const Eigen::Vector3d p = origin + 8.0 * i * a + 8.0 * j * b;
      SeedRecord r;
      r.cell = {static_cast<std::int32_t>(std::lround(p.x())), static_cast<std::int32_t>(std::lround(p.y())),
                static_cast<std::int32_t>(std::lround(p.z()))};
      records.push_back(r);
    }
  return records;
}

}  // namespace

TEST_CASE("the predicted normal cell is the quantized normal of the plane the seeds lie on",
          "[codec][normal_predictor]") {
  const FrameQuantizer quantizer(4, 0);
  // Planes whose normals sit well inside a cell, so rounding of the seed
  // cells cannot move them across a cell border.
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> planes = {
      {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)},
      {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)},
      {Eigen::Vector3d(1, 0, 0.3).normalized(), Eigen::Vector3d(0, 1, -0.2).normalized()},
  };
  for (const auto& [a, b] : planes) {
    const auto records = plane_of_seeds(a, b);
    const auto predicted = predict_normal_cells(records, 16, 4);
    const Eigen::Vector3d n = a.cross(b).normalized();
    const auto expected = quantizer.quantize(n, a);
    const std::size_t centre = records.size() / 2;
    REQUIRE(predicted[centre].has_value());
    CHECK((*predicted[centre])[0] == expected.normal_u);
    CHECK((*predicted[centre])[1] == expected.normal_v);
    // Flipping the plane's orientation changes nothing: normals are folded.
    const auto flipped = predict_normal_cells(plane_of_seeds(b, a), 16, 4);
    CHECK(flipped[centre] == predicted[centre]);
  }
}

TEST_CASE("collinear or isolated seeds give no prediction", "[codec][normal_predictor]") {
  std::vector<SeedRecord> line(10);
  for (int i = 0; i < 10; ++i) line[i].cell = {100 + 8 * i, 100, 100};
  for (const auto& p : predict_normal_cells(line, 16, 4)) CHECK_FALSE(p.has_value());
  std::vector<SeedRecord> far(3);
  far[0].cell = {0, 0, 0};
  far[1].cell = {1000, 0, 0};
  far[2].cell = {0, 1000, 0};
  for (const auto& p : predict_normal_cells(far, 16, 4)) CHECK_FALSE(p.has_value());
}
