// Codec parameters: defaults derived from the spacing, range checks, and the
// parameters blob (exact round trip; every damaged or invalid blob refused).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/coding/byte_stream.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/codec/parameters_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::CodecOptions;
using sspc::engine::CodecParameters;
using sspc::engine::derive_parameters;
using sspc::engine::parse_parameters;
using sspc::engine::serialize_parameters;
using sspc::engine::SpacingEstimate;
using sspc::engine::validate_parameters;
using sspc::test::grid_spacing;
using sspc::test::identical;
using sspc::test::same_bits;

// Derived parameters as the builds before filled direct points wrote them.
CodecParameters unfilled(CodecParameters p) {
  p.direct_point_fill = false;
  p.input_spacing = 0;
  p.radius_growth = {};
  p.seed_cells_by_lattice = false;
  p.dictionary_fits = false;
  return p;
}

// Derived parameters as the builds before the input's spacing (and the
// radius growth stored with it) wrote them.
CodecParameters without_spacing(CodecParameters p) {
  p.input_spacing = 0;
  p.radius_growth = {};
  p.seed_cells_by_lattice = false;
  p.dictionary_fits = false;
  return p;
}

ErrorCode parse_code(const std::vector<std::uint8_t>& bytes) {
  return sspc::test::code_of([&] { parse_parameters(bytes); });
}

}  // namespace

TEST_CASE("defaults follow from the spacing", "[codec][parameters]") {
  const SpacingEstimate s = grid_spacing();
  const CodecParameters p = derive_parameters(s, CodecOptions{});
  CHECK(p.bins == 16);
  CHECK(p.radius == Approx(s.radius_holding(256)).epsilon(1e-15));
  CHECK(p.min_neighbors == 16);
  CHECK(p.seed_step == Approx(p.radius / 8).epsilon(1e-15));
  CHECK(p.target_error == Approx(s.plane_fit_residual).epsilon(1e-15));
  CHECK(p.omp_error == Approx(0.5 * p.target_error).epsilon(1e-15));
  CHECK(p.coefficient_step == Approx(0.8 * p.target_error * 16).epsilon(1e-15));
  CHECK(p.direct_error == Approx(std::max(4 * p.target_error, p.radius / 8)).epsilon(1e-15));
  CHECK(p.direct_step * std::sqrt(3.0) / 2 <= p.direct_error);
  CHECK(p.direct_step * std::sqrt(3.0) / 2 > 0.999999 * p.direct_error);
  CHECK_FALSE(p.error_bound);
  CHECK(p.atoms == 12);
  CHECK(p.sparsity == 8);
  CHECK_NOTHROW(validate_parameters(p));
}

TEST_CASE("given options override the derived values", "[codec][parameters]") {
  CodecOptions o;
  o.radius = 0.3;
  o.bins = 8;
  o.atoms = 12;
  o.sparsity = 3;
  o.error = 0.002;
  o.min_neighbors = 5;
  const CodecParameters p = derive_parameters(grid_spacing(), o);
  CHECK(p.radius == 0.3);
  CHECK(p.bins == 8);
  CHECK(p.atoms == 12);
  CHECK(p.sparsity == 3);
  CHECK(p.target_error == 0.002);
  CHECK(p.min_neighbors == 5);
  CHECK(p.coefficient_step == Approx(0.8 * 0.002 * 8).epsilon(1e-15));
}

TEST_CASE("a dictionary smaller than the default sparsity is used whole", "[codec][parameters]") {
  // Only --atoms given: the default sparsity of 8 must not turn it into an error.
  for (int atoms : {1, 4, 7, 8, 9}) {
    CodecOptions o;
    o.atoms = atoms;
    const CodecParameters p = derive_parameters(grid_spacing(), o);
    CHECK(p.atoms == atoms);
    CHECK(p.sparsity == std::min(atoms, 8));
  }
}

TEST_CASE("a maximum error makes the direct error a bound", "[codec][parameters]") {
  CodecOptions o;
  o.max_error = 0.0123;
  const CodecParameters p = derive_parameters(grid_spacing(), o);
  CHECK(p.error_bound);
  CHECK(p.direct_error == 0.0123);
  CHECK(p.direct_step * std::sqrt(3.0) / 2 <= 0.0123);
  o.max_error = -1;
  CHECK_THROWS_AS(derive_parameters(grid_spacing(), o), sspc::Error);
}

TEST_CASE("a version 2 parameters blob has no direct layer", "[codec][parameters]") {
  CodecParameters p = unfilled(derive_parameters(grid_spacing(), CodecOptions{}));
  auto bytes = sspc::engine::serialize_parameters(p);
  // "SPP1" and the fields up to the dictionary bits: the blob version 2 wrote.
  bytes.resize(bytes.size() - 8 - 8 - 1);
  bytes[0] = 0x53, bytes[1] = 0x50, bytes[2] = 0x50, bytes[3] = 0x31;
  const CodecParameters back = sspc::engine::parse_parameters(bytes);
  CHECK(back.direct_error == 0);
  CHECK(back.direct_step == 0);
  CHECK_FALSE(back.error_bound);
  CHECK(back.radius == p.radius);
}

TEST_CASE("version 3 and 4 parameters blobs give tiles of one radius, and no sweeps", "[codec][parameters]") {
  const CodecParameters p = unfilled(derive_parameters(grid_spacing(), CodecOptions{}));
  REQUIRE(p.tile_radius_scales);
  REQUIRE(p.direct_sweeps);
  auto bytes = serialize_parameters(p);
  CHECK(bytes[3] == 0x34);  // "SPP4"
  CHECK(identical(parse_parameters(bytes), p));

  bytes[3] = 0x33;  // "SPP3": the same fields, direct points as lattice cells only
  CodecParameters v4 = p;
  v4.direct_sweeps = false;
  CHECK(identical(parse_parameters(bytes), v4));
  CHECK(serialize_parameters(v4) == bytes);

  bytes[3] = 0x32;  // "SPP2": tiles without a radius scale either
  CodecParameters v3 = v4;
  v3.tile_radius_scales = false;
  CHECK(identical(parse_parameters(bytes), v3));
  CHECK(serialize_parameters(v3) == bytes);

  bytes[3] = 0x39;  // a blob of a later version
  CHECK(parse_code(bytes) == sspc::ErrorCode::VersionUnsupported);
  bytes[3] = 0x41;  // no such blob
  CHECK(parse_code(bytes) == sspc::ErrorCode::Corrupted);
}

TEST_CASE("derived parameters fill the direct points, store the input's spacing, code seeds as a lattice and atoms as fits, as an SPP8 blob",
          "[codec][parameters]") {
  const CodecParameters derived = derive_parameters(grid_spacing(), CodecOptions{});
  REQUIRE(derived.direct_point_fill);
  REQUIRE_FALSE(derived.kept_points);
  CHECK(derived.input_spacing == grid_spacing().median_nn_distance);
  CHECK(derived.seed_cells_by_lattice);
  CHECK(derived.dictionary_fits);
  const auto spp8 = serialize_parameters(derived);
  CHECK(spp8[3] == 0x38);  // "SPP8"
  CHECK(identical(parse_parameters(spp8), derived));
  // "SPP7" has the same fields: only the tag tells how the atoms go.
  CodecParameters lattice_only = derived;
  lattice_only.dictionary_fits = false;
  const auto spp7 = serialize_parameters(lattice_only);
  CHECK(spp7[3] == 0x37);  // "SPP7"
  CHECK(std::equal(spp7.begin() + 4, spp7.end(), spp8.begin() + 4, spp8.end()));
  CHECK(identical(parse_parameters(spp7), lattice_only));
  // Atoms as fits go with seeds as a lattice.
  CodecParameters fits_only = derived;
  fits_only.seed_cells_by_lattice = false;
  CHECK(sspc::test::code_of([&] { serialize_parameters(fits_only); }) == sspc::ErrorCode::InvalidArgument);
  // "SPP6" has the same fields too: only the tag tells how the seeds go.
  CodecParameters p = lattice_only;
  p.seed_cells_by_lattice = false;
  auto bytes = serialize_parameters(p);
  CHECK(bytes[3] == 0x36);  // "SPP6"
  CHECK(std::equal(bytes.begin() + 4, bytes.end(), spp7.begin() + 4, spp7.end()));
  CHECK(identical(parse_parameters(bytes), p));
  // Seeds as a lattice go with the spacing (and so with a point mode).
  CodecParameters no_spacing = without_spacing(derived);
  no_spacing.seed_cells_by_lattice = true;
  CHECK(sspc::test::code_of([&] { serialize_parameters(no_spacing); }) == sspc::ErrorCode::InvalidArgument);
  // The "SPP5" fields first, the point mode last of them; then the spacing
  // and the radius growth.
  const std::vector<std::uint8_t> spp5 = serialize_parameters(without_spacing(p));
  CHECK(spp5[3] == 0x35);
  CHECK(spp5.back() == 2);  // the point mode
  REQUIRE(spp5.size() < bytes.size());
  CHECK(std::equal(spp5.begin() + 4, spp5.end(), bytes.begin() + 4));
  CHECK(identical(parse_parameters(spp5), without_spacing(p)));
  // The "SPP4" fields alone: the same parameters without the fill.
  std::vector<std::uint8_t> spp4(spp5.begin(), spp5.end() - 1);
  spp4[3] = 0x34;
  CHECK(identical(parse_parameters(spp4), unfilled(p)));
  CHECK(serialize_parameters(unfilled(p)) == spp4);
  // A mode this build does not know.
  std::vector<std::uint8_t> unknown_mode = spp5;
  unknown_mode.back() = 3;
  CHECK(sspc::test::code_of([&] { parse_parameters(unknown_mode); }) == sspc::ErrorCode::VersionUnsupported);
  // A spacing that is not positive and finite, or a blob that ends early, is corrupt.
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    std::vector<std::uint8_t> b = bytes;
    std::memcpy(b.data() + spp5.size(), &bad, 8);
    CHECK(sspc::test::code_of([&] { parse_parameters(b); }) == sspc::ErrorCode::Corrupted);
  }
  std::vector<std::uint8_t> short_blob(bytes.begin(), bytes.end() - 1);
  CHECK_THROWS_AS(parse_parameters(short_blob), sspc::Error);
  // The radius growth: every rule round-trips; an unknown rule or a factor
  // under 1 is corrupt.
  for (const auto& growth : {sspc::engine::RadiusGrowth{1, false, 0}, sspc::engine::RadiusGrowth{1, true, 0},
                             sspc::engine::RadiusGrowth{2.5, true, 0.04}}) {
    CodecParameters g = p;
    g.radius_growth = growth;
    CHECK(identical(parse_parameters(serialize_parameters(g)), g));
  }
  std::vector<std::uint8_t> bad_rule = bytes;
  bad_rule[spp5.size() + 8] = 3;
  CHECK(sspc::test::code_of([&] { parse_parameters(bad_rule); }) == sspc::ErrorCode::Corrupted);
  std::vector<std::uint8_t> bad_factor = bytes;
  const double half = 0.5;
  std::memcpy(bad_factor.data() + spp5.size() + 9, &half, 8);
  CHECK(sspc::test::code_of([&] { parse_parameters(bad_factor); }) == sspc::ErrorCode::Corrupted);
  // Filled direct points need a direct layer with sweeps, and resampled points.
  CodecParameters kept = p;
  kept.kept_points = true;
  kept.error_bound = true;
  CHECK_THROWS_AS(sspc::engine::validate_parameters(kept), sspc::Error);
  CodecParameters no_sweeps = p;
  no_sweeps.direct_sweeps = false;
  CHECK_THROWS_AS(sspc::engine::validate_parameters(no_sweeps), sspc::Error);
  // The spacing is stored only with a point mode.
  CodecParameters no_mode = unfilled(p);
  no_mode.input_spacing = 0.01;
  CHECK_THROWS_AS(sspc::engine::validate_parameters(no_mode), sspc::Error);
}

TEST_CASE("a tile's radius scale goes toward its own density in half octaves, within bounds",
          "[codec][parameters]") {
  using sspc::engine::radius_scale_for;
  CodecParameters p = derive_parameters(grid_spacing(), CodecOptions{});
  const double R = p.radius;
  const double roomy = 100 * R;  // no halo bound
  // Within a factor of sqrt(2) either way: the container's own.
  CHECK(radius_scale_for(p, R, roomy) == 0);
  CHECK(radius_scale_for(p, 1.4 * R, roomy) == 0);
  CHECK(radius_scale_for(p, R / 1.4, roomy) == 0);
  // Whole half octaves toward the wanted radius, never past it.
  CHECK(radius_scale_for(p, 1.5 * R, roomy) == 1);
  CHECK(radius_scale_for(p, 2.1 * R, roomy) == 2);
  CHECK(radius_scale_for(p, 0.6 * R, roomy) == -1);
  CHECK(radius_scale_for(p, 0.45 * R, roomy) == -2);
  // The halo bounds a sparse tile; the seed step (R / 8) a dense one.
  CHECK(radius_scale_for(p, 4 * R, 1.5 * R) == 1);
  CHECK(radius_scale_for(p, 4 * R, R) == 0);
  CHECK(radius_scale_for(p, 4 * R, 0) == 0);
  CHECK(radius_scale_for(p, 1e-6 * R, roomy) == -6);
  p.seed_step = R / 2;
  CHECK(radius_scale_for(p, 1e-6 * R, roomy) == -2);
  // No measurable density: the container's radius.
  CHECK(radius_scale_for(p, 0, roomy) == 0);
  CHECK(radius_scale_for(p, std::numeric_limits<double>::infinity(), roomy) == 0);
  CHECK(radius_scale_for(p, std::nan(""), roomy) == 0);

  const CodecParameters scaled = sspc::engine::tile_parameters(p, 2);
  CHECK(scaled.radius == 2 * R);
  CHECK(scaled.seed_step == p.seed_step);
  CHECK(scaled.target_error == p.target_error);
  CHECK(sspc::test::code_of([&] { sspc::engine::tile_parameters(p, -3); }) ==
        ErrorCode::InvalidArgument);  // R / 2^1.5 is below the seed step R / 2
}

TEST_CASE("a noise-free cloud still gets a positive error target", "[codec][parameters]") {
  SpacingEstimate s = grid_spacing();
  s.plane_fit_residual = 0;
  const CodecParameters p = derive_parameters(s, CodecOptions{});
  CHECK(p.target_error == Approx(p.radius * 1e-3).epsilon(1e-15));
}

TEST_CASE("unusable options are invalid arguments", "[codec][parameters]") {
  auto code = [](const SpacingEstimate& s, const CodecOptions& o) {
    return sspc::test::code_of([&] { derive_parameters(s, o); });
  };
  const SpacingEstimate s = grid_spacing();
  CodecOptions o;
  o.bins = 3;
  CHECK(code(s, o) == ErrorCode::InvalidArgument);
  o.bins = 65;
  CHECK(code(s, o) == ErrorCode::InvalidArgument);
  CHECK(code(SpacingEstimate{}, CodecOptions{}) == ErrorCode::InvalidArgument);
  CodecOptions bad_radius;
  bad_radius.radius = -1;
  CHECK(code(s, bad_radius) == ErrorCode::InvalidArgument);
  bad_radius.radius = std::numeric_limits<double>::infinity();
  CHECK(code(s, bad_radius) == ErrorCode::InvalidArgument);
  CodecOptions bad_sparsity;
  bad_sparsity.atoms = 4;
  bad_sparsity.sparsity = 5;
  CHECK(code(s, bad_sparsity) == ErrorCode::InvalidArgument);
  CodecOptions bad_error;
  bad_error.error = 0;
  CHECK(code(s, bad_error) == ErrorCode::InvalidArgument);
  CodecOptions radius_only;
  radius_only.radius = 1.0;
  CHECK_NOTHROW(derive_parameters(SpacingEstimate{}, radius_only));
}

TEST_CASE("validate_parameters names each out-of-range field", "[codec][parameters]") {
  const CodecParameters good = sspc::test::test_parameters();
  REQUIRE_NOTHROW(validate_parameters(good));
  const std::vector<std::function<void(CodecParameters&)>> breakers{
      [](CodecParameters& p) { p.bins = 2; },
      [](CodecParameters& p) { p.radius = 0; },
      [](CodecParameters& p) { p.radius = std::nan(""); },
      [](CodecParameters& p) { p.min_neighbors = 0; },
      [](CodecParameters& p) { p.seed_step = 2 * p.radius; },
      [](CodecParameters& p) { p.normal_bits = 13; },
      [](CodecParameters& p) { p.angle_bits = -1; },
      [](CodecParameters& p) { p.atoms = 1025; },
      [](CodecParameters& p) { p.sparsity = p.atoms + 1; },
      [](CodecParameters& p) { p.target_error = -0.1; },
      [](CodecParameters& p) { p.omp_error = std::numeric_limits<double>::infinity(); },
      [](CodecParameters& p) { p.coefficient_step = 0; },
      [](CodecParameters& p) { p.dead_zone = 0.5; },
      [](CodecParameters& p) { p.dictionary_bits = 17; },
  };
  for (std::size_t k = 0; k < breakers.size(); ++k) {
    CodecParameters p = good;
    breakers[k](p);
    INFO("breaker " << k);
    CHECK(sspc::test::code_of([&] { validate_parameters(p); }) == ErrorCode::InvalidArgument);
  }
}

TEST_CASE("the parameters blob round-trips bit for bit", "[codec][parameters]") {
  const CodecParameters derived = derive_parameters(grid_spacing(), CodecOptions{});
  CHECK(identical(parse_parameters(serialize_parameters(derived)), derived));
  CodecParameters edge = sspc::test::test_parameters(1024, 64);
  edge.radius = 1e-300;
  edge.seed_step = 1e-300;
  edge.min_neighbors = 1 << 20;
  edge.normal_bits = 12;
  edge.angle_bits = 0;
  edge.dead_zone = 0;
  edge.dictionary_bits = 16;
  edge.omp_error = 0;
  CHECK(identical(parse_parameters(serialize_parameters(edge)), edge));
}

TEST_CASE("damaged parameters blobs are refused", "[codec][parameters]") {
  const std::vector<std::uint8_t> blob =
      serialize_parameters(derive_parameters(grid_spacing(), CodecOptions{}));
  for (std::size_t n = 0; n < blob.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    CHECK(parse_code({blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(n)}) == ErrorCode::Truncated);
  }
  auto padded = blob;
  padded.push_back(0);
  CHECK(parse_code(padded) == ErrorCode::Corrupted);
  auto wrong_tag = blob;
  wrong_tag[0] ^= 1;
  CHECK(parse_code(wrong_tag) == ErrorCode::Corrupted);
}

TEST_CASE("blobs holding invalid values are refused as corrupted", "[codec][parameters]") {
  const CodecParameters good = sspc::test::test_parameters();
  CodecParameters p = good;
  p.bins = 3;
  CHECK(parse_code(serialize_parameters(p)) == ErrorCode::Corrupted);
  p = good;
  p.radius = std::nan("");
  CHECK(parse_code(serialize_parameters(p)) == ErrorCode::Corrupted);
  p = good;
  p.dead_zone = -0.0001;
  CHECK(parse_code(serialize_parameters(p)) == ErrorCode::Corrupted);
  p = good;
  p.sparsity = p.atoms + 1;
  CHECK(parse_code(serialize_parameters(p)) == ErrorCode::Corrupted);
  // A count over the blob's limit is refused before it is used.
  p = good;
  p.bins = 1 << 21;
  CHECK(parse_code(serialize_parameters(p)) == ErrorCode::LimitExceeded);
}

TEST_CASE("every single bit flip of a blob parses to a valid set or throws",
          "[codec][parameters]") {
  const std::vector<std::uint8_t> blob = serialize_parameters(sspc::test::test_parameters());
  int refused = 0;
  for (std::size_t byte = 0; byte < blob.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      auto damaged = blob;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      try {
        const CodecParameters p = parse_parameters(damaged);
        CHECK_NOTHROW(validate_parameters(p));
      } catch (const sspc::Error& e) {
        const ErrorCode c = e.code();
        CHECK((c == ErrorCode::Truncated || c == ErrorCode::Corrupted || c == ErrorCode::LimitExceeded));
        ++refused;
      }
    }
  CHECK(refused > 0);
}

TEST_CASE("the default dictionary grows with the patches it serves", "[codec][parameters]") {
  using sspc::engine::default_atom_count;
  CHECK(default_atom_count(0) == 12);
  CHECK(default_atom_count(std::nan("")) == 12);
  CHECK(default_atom_count(125) == 12);       // a LiDAR frame
  CHECK(default_atom_count(3300) == 12);      // the merged bunny
  CHECK(default_atom_count(12'000) == 12);
  CHECK(default_atom_count(20'000) == 20);
  CHECK(default_atom_count(32'805) == 32);    // a 5 M point city scene
  CHECK(default_atom_count(3.3e6) == 32);     // 500 M points
  for (double n = 1000; n < 1e6; n *= 1.3) CHECK(default_atom_count(n) <= default_atom_count(1.3 * n));
}
