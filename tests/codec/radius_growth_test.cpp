// The radius's growth with --error: the default radius follows the root of
// a large error up to its cap, the parameters store how it grew, and a
// radius held under the halo keeps the error's growth.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>

#include "engine/codec/codec_parameters.hpp"
#include "tests/codec/parameters_test_support.hpp"

namespace {

using sspc::engine::CodecOptions;
using sspc::engine::CodecParameters;
using sspc::engine::derive_parameters;
using sspc::engine::parse_parameters;
using sspc::engine::serialize_parameters;
using sspc::engine::SpacingEstimate;
using sspc::test::grid_spacing;
using sspc::test::identical;

}  // namespace

TEST_CASE("past twice the noise the default radius grows as the root of the error, at most 8x",
          "[codec][parameters]") {
  using sspc::engine::radius_growth_for_error;
  const SpacingEstimate s = grid_spacing();
  const double noise = s.plane_fit_residual;
  const double density_radius = s.radius_holding(256);
  CHECK(radius_growth_for_error(s, 16, std::nullopt) == 1);
  // The default and errors up to twice the noise keep the density's radius.
  for (double multiple : {0.5, 1.0, 1.5, 2.0}) {
    CodecOptions o;
    o.error = multiple * noise;
    CHECK(radius_growth_for_error(s, 16, o.error) == 1);
    CHECK(derive_parameters(s, o).radius == derive_parameters(s, CodecOptions{}).radius);
  }
  double previous = 1;
  for (double multiple : {3.0, 4.0, 8.0, 16.0, 64.0, 128.0, 512.0}) {
    CodecOptions o;
    o.error = multiple * noise;
    const double growth = radius_growth_for_error(s, 16, o.error);
    INFO(multiple << "x the noise: growth " << growth);
    CHECK(growth > 1);
    CHECK(growth >= previous);
    CHECK(growth <= 8);
    CHECK(growth == Approx(std::min(std::sqrt(multiple / 2), 8.0)).epsilon(1e-12));
    const CodecParameters p = derive_parameters(s, o);
    CHECK(p.radius == Approx(density_radius * growth).epsilon(1e-12));
    CHECK(p.direct_error == Approx(std::max(4 * p.target_error, p.radius / 8)).epsilon(1e-15));
    previous = growth;
  }
  // A given radius is the user's, whatever the error.
  CodecOptions given;
  given.error = 64 * noise;
  given.radius = 0.3;
  CHECK(derive_parameters(s, given).radius == 0.3);
}

TEST_CASE("the parameters carry the radius growth and the error from which R grows no more",
          "[codec][parameters]") {
  using sspc::engine::error_stopping_radius_growth;
  using sspc::engine::most_radius_growth;
  using sspc::engine::radius_growth_for_error;
  const SpacingEstimate s = grid_spacing();
  const double noise = s.plane_fit_residual;
  const double stop = error_stopping_radius_growth(s, 16);
  // The cap of the growth rule, and not before it.
  CHECK(stop == Approx(sspc::engine::noise_multiple_stopping_radius_growth() * noise).epsilon(1e-15));
  CHECK(radius_growth_for_error(s, 16, stop) == Approx(most_radius_growth()).epsilon(1e-12));
  CHECK(radius_growth_for_error(s, 16, 0.99 * stop) < most_radius_growth());
  CHECK(radius_growth_for_error(s, 16, 4 * stop) == most_radius_growth());
  // The default follows a larger error from the same point.
  const CodecParameters d = derive_parameters(s, CodecOptions{});
  CHECK(d.radius_growth.stop_known);
  CHECK(d.radius_growth.factor == 1);
  CHECK(d.radius_growth.stop_error == stop);
  for (double multiple : {1.0, 4.0, 16.0, 64.0, 128.0, 256.0}) {
    CodecOptions o;
    o.error = multiple * noise;
    const CodecParameters p = derive_parameters(s, o);
    INFO(multiple << "x the noise");
    CHECK(p.radius_growth.stop_known);
    CHECK(p.radius_growth.factor == radius_growth_for_error(s, 16, o.error));
    CHECK(p.radius_growth.stop_error == stop);
    CHECK((p.target_error >= p.radius_growth.stop_error) == (p.radius_growth.factor == most_radius_growth()));
  }
  // A given radius does not follow the error.
  CodecOptions given;
  given.error = 16 * noise;
  given.radius = 0.3;
  const CodecParameters g = derive_parameters(s, given);
  CHECK(g.radius_growth.stop_known);
  CHECK(g.radius_growth.factor == 1);
  CHECK(g.radius_growth.stop_error == 0);
  // A file's parameters say so from "SPP6" on; an older blob's do not.
  const CodecParameters stored = parse_parameters(serialize_parameters(d));
  CHECK(stored.radius_growth.stop_known);
  CHECK(stored.radius_growth.stop_error == d.radius_growth.stop_error);
  CHECK(stored.radius_growth.factor == d.radius_growth.factor);
  CodecParameters older = d;
  older.input_spacing = 0;
  older.seed_cells_by_lattice = false;  // as before "SPP7"
  older.dictionary_fits = false;
  CHECK_FALSE(parse_parameters(serialize_parameters(older)).radius_growth.stop_known);
}

TEST_CASE("a default radius held under the halo keeps the error's growth", "[codec][parameters]") {
  const SpacingEstimate s = grid_spacing();
  CodecOptions o;
  o.error = 32 * s.plane_fit_residual;
  const CodecParameters free = derive_parameters(s, o);
  CodecOptions held = o;
  held.largest_radius = 0.5 * free.radius;
  const CodecParameters p = derive_parameters(s, held);
  CHECK(p.radius == *held.largest_radius);
  CHECK(p.radius_growth.factor == free.radius_growth.factor);
  CHECK(p.radius_growth.stop_error == free.radius_growth.stop_error);
  // Every other field as with that radius given.
  CodecOptions given = o;
  given.radius = held.largest_radius;
  CodecParameters same = derive_parameters(s, given);
  same.radius_growth = p.radius_growth;
  CHECK(identical(p, same));
  // A bound above the radius changes nothing.
  held.largest_radius = 2 * free.radius;
  CHECK(identical(derive_parameters(s, held), free));
}
