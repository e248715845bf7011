// Attribute metrics of `sspc compare`: PSNR, agreement and RMS with their
// ceilings on clouds whose nearest neighbours are known, and on a real LAS
// file against itself (skipped without the shared data).
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/point_block.hpp"
#include "streaming/cloud_loader.hpp"
#include "tools/attribute_comparison.hpp"

namespace {

using sspc::io::AttributeField;
using sspc::io::PointBlock;
using sspc::io::ScalarType;
using sspc::tools::AttributeComparison;
using sspc::tools::AttributeMeasure;
using sspc::tools::AttributePresence;
using sspc::tools::AttributeReport;

constexpr double kInf = std::numeric_limits<double>::infinity();

// `n` points on the x axis at x0, x0 + step, ..., with the given fields, all
// values zero.
PointBlock line_cloud(std::size_t n, double x0, double step, const std::vector<AttributeField>& fields) {
  PointBlock block;
  for (std::size_t i = 0; i < n; ++i) block.xyz.insert(block.xyz.end(), {x0 + step * double(i), 0.0, 0.0});
  block.set_attribute_fields(fields);
  block.attributes.resize(n);
  return block;
}

void fill(PointBlock& block, const std::string& name, const std::vector<double>& values) {
  const std::size_t f = *block.attributes.find(name);
  REQUIRE(values.size() == block.size());
  for (std::size_t i = 0; i < values.size(); ++i) block.attributes.set(f, i, values[i]);
}

const AttributeComparison& find(const AttributeReport& report, const std::string& name) {
  for (const AttributeComparison& c : report.attributes)
    if (c.name == name) return c;
  FAIL("no attribute " << name);
  return report.attributes.front();
}

std::vector<AttributeField> las_like_fields() {
  return {sspc::io::make_attribute_field("intensity", ScalarType::U16),
          sspc::io::make_attribute_field("classification", ScalarType::U8),
          sspc::io::make_attribute_field("gps_time", ScalarType::F64),
          sspc::io::make_attribute_field("red", ScalarType::U16),
          sspc::io::make_attribute_field("green", ScalarType::U16),
          sspc::io::make_attribute_field("blue", ScalarType::U16)};
}

// A 40-point cloud with 8-bit colour, intensity up to 1000 and GPS times
// near 3e8 s.
PointBlock las_like_cloud() {
  PointBlock block = line_cloud(40, 0.0, 1.0, las_like_fields());
  std::vector<double> intensity, classes, time, red, green, blue;
  for (std::size_t i = 0; i < 40; ++i) {
    intensity.push_back(i == 17 ? 1000.0 : double(10 * i));
    classes.push_back(double(i % 3 + 1));
    time.push_back(3.0e8 + 0.01 * double(i));
    red.push_back(double(5 * i));
    green.push_back(double(200 - 4 * i));
    blue.push_back(double(i % 7) * 30.0);
  }
  fill(block, "intensity", intensity);
  fill(block, "classification", classes);
  fill(block, "gps_time", time);
  fill(block, "red", red);
  fill(block, "green", green);
  fill(block, "blue", blue);
  return block;
}

}  // namespace

TEST_CASE("identical clouds give infinite PSNR, full agreement and zero RMS", "[tools][attributes]") {
  const PointBlock cloud = las_like_cloud();
  const AttributeReport report = sspc::tools::compare_attributes(cloud, cloud);
  REQUIRE(report.attributes.size() == 6);
  for (const AttributeComparison& c : report.attributes) {
    INFO(c.name);
    REQUIRE(c.presence == AttributePresence::Both);
    REQUIRE(c.value() == c.ceiling_value());
    REQUIRE(c.gap() == 0);
  }
  REQUIRE(find(report, "intensity").measure == AttributeMeasure::Psnr);
  REQUIRE(find(report, "intensity").value() == kInf);
  REQUIRE(find(report, "intensity").peak == 1000);
  REQUIRE(find(report, "classification").measure == AttributeMeasure::Agreement);
  REQUIRE(find(report, "classification").value() == 1.0);
  REQUIRE(find(report, "gps_time").measure == AttributeMeasure::Rms);
  REQUIRE(find(report, "gps_time").value() == 0.0);
  // Colour channels take the colour peak, 8-bit here.
  REQUIRE(find(report, "red").peak == 255);
  REQUIRE(report.colour);
  REQUIRE(report.colour->peak == 255);
  REQUIRE(report.colour->value() == kInf);
}

TEST_CASE("a known perturbation gives the analytic PSNR and RMS", "[tools][attributes]") {
  const PointBlock ref = las_like_cloud();
  PointBlock test = ref;
  // Intensity off by +-4 on alternate points: MSE 16 both ways.
  const std::size_t fi = *test.attributes.find("intensity");
  const std::size_t fg = *test.attributes.find("green");
  const std::size_t ft = *test.attributes.find("gps_time");
  for (std::size_t i = 0; i < test.size(); ++i) {
    test.attributes.set(fi, i, test.attributes.get(fi, i) + (i % 2 ? 4.0 : -4.0) + (i == 0 ? 8.0 : 0.0));
    test.attributes.set(fg, i, test.attributes.get(fg, i) + 10);
    test.attributes.set(ft, i, test.attributes.get(ft, i) + 1e-3);
  }
  const AttributeReport report = sspc::tools::compare_attributes(ref, test);
  // Point 0 went from 0 to +4: still 4 away.
  const AttributeComparison& intensity = find(report, "intensity");
  REQUIRE(intensity.value() == Approx(10 * std::log10(1000.0 * 1000.0 / 16.0)));
  REQUIRE(intensity.ref_to_test() == Approx(intensity.value()));
  REQUIRE(intensity.test_to_ref() == Approx(intensity.value()));
  // Same positions: the ceiling is exact transfer.
  REQUIRE(intensity.ceiling_value() == kInf);
  REQUIRE(intensity.gap() == kInf);
  // Green + 10 moves the luma by 7.152.
  REQUIRE(report.colour->value() == Approx(20 * std::log10(255.0 / 7.152)));
  REQUIRE(find(report, "green").value() == Approx(20 * std::log10(255.0 / 10.0)));
  REQUIRE(find(report, "red").value() == kInf);
  // Times near 3e8 s keep a millisecond to well under a microsecond.
  REQUIRE(find(report, "gps_time").value() == Approx(1e-3).epsilon(1e-4));
  REQUIRE(find(report, "classification").value() == 1.0);
}

TEST_CASE("categorical agreement both ways, with the ceiling of a coarser test cloud",
          "[tools][attributes]") {
  const std::vector<AttributeField> fields = {sspc::io::make_attribute_field("classification", ScalarType::U8)};
  // REF at x = 0..9; TEST at x = 0.4, 2.4, ..., 8.4, so REF points 2k and
  // 2k+1 both have TEST point k nearest, and TEST point k has REF point 2k.
  PointBlock ref = line_cloud(10, 0.0, 1.0, fields);
  PointBlock test = line_cloud(5, 0.4, 2.0, fields);
  fill(ref, "classification", {1, 1, 2, 3, 3, 3, 4, 5, 5, 5});
  fill(test, "classification", {1, 2, 9, 4, 5});
  const AttributeReport report = sspc::tools::compare_attributes(ref, test);
  const AttributeComparison& c = find(report, "classification");
  REQUIRE(c.measure == AttributeMeasure::Agreement);
  // REF 3, 4, 5 and 7 disagree with their TEST point; TEST 2 with REF 4.
  REQUIRE(c.ref_to_test() == Approx(0.6));
  REQUIRE(c.test_to_ref() == Approx(0.8));
  REQUIRE(c.value() == Approx(0.6));
  // With REF's values moved over, REF 3 and 7 still disagree.
  REQUIRE(c.ceiling.forward_agreement == 1.0);
  REQUIRE(c.ceiling.backward_agreement == Approx(0.8));
  REQUIRE(c.ceiling_value() == Approx(0.8));
  REQUIRE(c.gap() == Approx(0.2));
  REQUIRE(!report.colour);
}

TEST_CASE("attributes in one file only are listed as such", "[tools][attributes]") {
  PointBlock ref = line_cloud(4, 0.0, 1.0,
                              {sspc::io::make_attribute_field("intensity", ScalarType::U16),
                               sspc::io::make_attribute_field("nir", ScalarType::U16)});
  PointBlock test = line_cloud(4, 0.0, 1.0,
                               {sspc::io::make_attribute_field("intensity", ScalarType::U16),
                                sspc::io::make_attribute_field("user_data", ScalarType::U8)});
  fill(ref, "intensity", {1, 2, 3, 4});
  fill(test, "intensity", {1, 2, 3, 5});
  const AttributeReport report = sspc::tools::compare_attributes(ref, test);
  REQUIRE(report.attributes.size() == 3);
  REQUIRE(report.attributes[0].name == "intensity");
  REQUIRE(report.attributes[0].value() == Approx(10 * std::log10(16.0 / 0.25)));
  REQUIRE(report.attributes[1].name == "nir");
  REQUIRE(report.attributes[1].presence == AttributePresence::RefOnly);
  REQUIRE(report.attributes[2].name == "user_data");
  REQUIRE(report.attributes[2].presence == AttributePresence::TestOnly);

  // A continuous attribute that is never positive has no PSNR peak.
  PointBlock angle_ref = line_cloud(3, 0.0, 1.0, {sspc::io::make_attribute_field("scan_angle", ScalarType::I16)});
  PointBlock angle_test = angle_ref;
  fill(angle_ref, "scan_angle", {-3, -2, -1});
  fill(angle_test, "scan_angle", {-3, -2, -4});
  const AttributeReport angles = sspc::tools::compare_attributes(angle_ref, angle_test);
  REQUIRE(angles.attributes[0].measure == AttributeMeasure::Rms);
  REQUIRE(angles.attributes[0].value() == Approx(std::sqrt(3.0)));
  REQUIRE(sspc::tools::compare_attributes(line_cloud(3, 0, 1, {}), line_cloud(3, 0, 1, {})).empty());
}

TEST_CASE("autzen_trim.las against itself", "[tools][attributes][data]") {
  const std::filesystem::path path = std::filesystem::path(SSPC_SHARED_DATA) / "las" / "autzen_trim.las";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: autzen_trim.las is absent from " << SSPC_SHARED_DATA << "/las");
    return;
  }
  const sspc::streaming::LoadedCloud cloud = sspc::streaming::load_cloud(path.string());
  REQUIRE(cloud.points.size() == cloud.declared_points);
  REQUIRE(cloud.points.attributes.size() == cloud.points.size());
  const AttributeReport report = sspc::tools::compare_attributes(cloud.points, cloud.points);
  for (const char* name : {"intensity", "classification", "gps_time", "red", "green", "blue"}) {
    INFO(name);
    REQUIRE(find(report, name).presence == AttributePresence::Both);
  }
  // No two points of this file share a position with different values, so
  // every point's nearest is itself.
  for (const AttributeComparison& c : report.attributes) {
    INFO(c.name);
    REQUIRE(c.value() == (c.measure == AttributeMeasure::Psnr        ? kInf
                          : c.measure == AttributeMeasure::Agreement ? 1.0
                                                                     : 0.0));
    REQUIRE(c.value() == c.ceiling_value());
  }
  REQUIRE(find(report, "intensity").peak == 254);
  // 8-bit colour in 16-bit fields.
  REQUIRE(find(report, "red").peak == 255);
  REQUIRE(report.colour);
  REQUIRE(report.colour->value() == kInf);
}
