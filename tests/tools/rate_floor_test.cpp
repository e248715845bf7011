// The rate-floor line of `sspc info` and the compressor's summary follows
// how R grows with the error (tools/rate_floor.hpp).
#include "tools/rate_floor.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

namespace sspc::tools {
namespace {

using engine::CodecOptions;
using engine::CodecParameters;
using engine::TileStream;

engine::SpacingEstimate noisy_grid() {
  engine::SpacingEstimate s;
  s.median_nn_distance = 0.01;
  s.surface_density = 1e4;
  s.plane_fit_residual = 0.0007;
  return s;
}

CodecParameters at_error(double multiple_of_noise) {
  CodecOptions o;
  o.error = multiple_of_noise * noisy_grid().plane_fit_residual;
  return engine::derive_parameters(noisy_grid(), o);
}

// A low-rate file of 10,000 bytes: patch bytes, the coefficients given,
// the rest container and dictionary; no direct points.
CodedBytes low_rate_bytes(std::uint64_t coefficients) {
  CodedBytes b;
  b.streams[static_cast<int>(TileStream::Seeds)] = 3000;
  b.streams[static_cast<int>(TileStream::Frames)] = 1500;
  b.streams[static_cast<int>(TileStream::Supports)] = 600;
  b.streams[static_cast<int>(TileStream::Densities)] = 900;
  b.streams[static_cast<int>(TileStream::Coefficients)] = coefficients;
  b.file = 10'000;
  return b;
}

bool says(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

TEST_CASE("info rate floor: below the radius cap the line says a larger error still lowers the rate", "[tools][rate_floor]") {
  const CodedBytes b = low_rate_bytes(200);
  const double cap = engine::noise_multiple_stopping_radius_growth();
  for (double multiple : {1.0, 16.0, 64.0, 0.999 * cap}) {
    const CodecParameters p = at_error(multiple);
    INFO(multiple << "x the noise");
    REQUIRE(p.target_error < p.radius_growth.stop_error);
    const ErrorReach r = error_reach(p, b);
    CHECK(r.radius == RadiusReach::Growing);
    CHECK(r.few_coefficients);
    CHECK_FALSE(r.floor);
    // Every patch byte falls with R.
    CHECK(r.bytes == 200 + 6000);
    const std::string text = rate_floor_text(p, b, r);
    CHECK(says(text, "not reached"));
    CHECK(says(text, "still widens R"));
    CHECK(says(text, "from --error " + number(p.radius_growth.stop_error)));
    CHECK_FALSE(says(text, "can save at most"));
  }
}

TEST_CASE("info rate floor: at and past the radius cap the floor is the cap's error and only the coefficients follow",
          "[tools][rate_floor]") {
  const CodedBytes b = low_rate_bytes(200);
  const double cap = engine::noise_multiple_stopping_radius_growth();
  // The cap's error as the line prints it, six digits, may round below it.
  for (double multiple : {cap * (1 - 4e-6), cap, 2 * cap, 8 * cap}) {
    const CodecParameters p = at_error(multiple);
    INFO(multiple << "x the noise");
    const ErrorReach r = error_reach(p, b);
    CHECK(r.radius == RadiusReach::AtCap);
    CHECK(r.floor);
    CHECK(r.bytes == 200);
    const std::string text = rate_floor_text(p, b, r);
    CHECK(says(text, "R is at its cap"));
    CHECK(says(text, "from --error " + number(p.radius_growth.stop_error)));
    // The direct distance, 4 E, has long passed R/8 there.
    CHECK(r.direct);
    CHECK(says(text, "can save at most 2.0 % of these bytes (coefficients and direct points)"));
  }
}

TEST_CASE("info rate floor: a given radius is a floor at any error, a file's parameters say where R stops, an older file's what holds with R held",
          "[tools][rate_floor]") {
  const CodedBytes b = low_rate_bytes(200);
  CodecOptions o;
  o.error = 4 * noisy_grid().plane_fit_residual;
  o.radius = 0.2;
  const CodecParameters given = engine::derive_parameters(noisy_grid(), o);
  const ErrorReach g = error_reach(given, b);
  CHECK(g.radius == RadiusReach::Given);
  CHECK(g.floor);
  CHECK(says(rate_floor_text(given, b, g), "R does not follow --error (--radius)"));

  // A file's parameters carry the growth ("SPP6"): the same reach as the encoder's.
  const CodecParameters stored = engine::parse_parameters(engine::serialize_parameters(at_error(16)));
  CHECK(error_reach(stored, b).radius == RadiusReach::Growing);
  CHECK(stored.radius_growth.stop_error == at_error(16).radius_growth.stop_error);
  // An older file's ("SPP5") do not.
  CodecParameters older = at_error(16);
  older.input_spacing = 0;
  older.seed_cells_by_lattice = false;  // as before "SPP7"
  older.dictionary_fits = false;
  const CodecParameters parsed = engine::parse_parameters(engine::serialize_parameters(older));
  const ErrorReach u = error_reach(parsed, b);
  CHECK(u.radius == RadiusReach::Unknown);
  CHECK(u.bytes == 200);
  const std::string text = rate_floor_text(parsed, b, u);
  CHECK(says(text, "with R held"));
  CHECK(says(text, "the parameters do not record where it stops"));
}

TEST_CASE("info rate floor: no line while the coefficients are a fifth of the file or more, nor for kept points",
          "[tools][rate_floor]") {
  const CodedBytes many = low_rate_bytes(2500);
  const CodecParameters capped = at_error(4 * engine::noise_multiple_stopping_radius_growth());
  const ErrorReach r = error_reach(capped, many);
  CHECK_FALSE(r.few_coefficients);
  CHECK_FALSE(r.floor);
  CHECK(rate_floor_text(capped, many, r).empty());

  CodecParameters kept = capped;
  kept.kept_points = true;
  const CodedBytes few = low_rate_bytes(200);
  CHECK(rate_floor_text(kept, few, error_reach(kept, few)).empty());
}

}  // namespace sspc::tools
