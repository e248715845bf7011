#include "engine/codec/codec_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/coding/byte_stream.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// Quantization and sparse-coding targets as fractions of the accuracy E.
// A surface-fitting codec cannot beat the scanner noise, so E is spent on
// approximation and quantization error that adds to it in quadrature.
// With the direct layer taking the misfits, a coarser coefficient step
// (0.8 against 0.5) saved 10 % of the bits on the Stanford scans for
// +3-5 % D2, and left the LiDAR scans' D2 within 1 %.
constexpr double kOmpErrorShare = 0.5;
constexpr double kCoefficientStepShare = 0.8;
constexpr double kSeedStepPerRadius = 1.0 / 8;

// Where patches miss by more than this, points are coded directly. Below a
// few noise levels the direct layer would code noise; past a fraction of R
// it would leave the misfits of wrong patches (two layers, thin parts)
// in place.
constexpr double kDirectErrorPerNoise = 4;
constexpr double kDirectErrorPerRadius = 1.0 / 8;

// Up to twice the noise the patches stay at the density's radius (the
// core targets at the noise level are held there); past it R grows as the
// square root of E (a patch's sagitta, R^2 / 2r, then grows with E), so
// that it still grows at 64x the noise. Growth in proportion to E, capped
// at 4x, lost 6-9 dB of D2 from 4x to 8x on the bunny and the generated
// city and stopped lowering the rate past 8x (docs/results.md, "the
// low-rate end").
constexpr double kErrorBeforeRadiusGrowth = 2;
constexpr double kRadiusGrowthPerError = 0.5;
constexpr double kMostRadiusGrowth = 8;

// The error a default run takes: the noise the spacing samples measured,
// and for a noise-free cloud a thousandth of the radius.
double measured_noise(const SpacingEstimate& spacing, double radius) {
  return std::max(spacing.plane_fit_residual, radius * 1e-3);
}

// The noise the growth of R is measured in: the default's, at the
// density's radius.
double growth_noise(const SpacingEstimate& spacing, int bins) {
  return measured_noise(spacing, spacing.radius_holding(static_cast<double>(bins) * bins));
}

bool grows(double noise) { return noise > 0 && std::isfinite(noise); }

// The one rule for R's growth, and the multiple of the noise where it
// reaches its cap (its inverse there).
double growth_at(double error, double noise) {
  if (!grows(noise) || !(error > kErrorBeforeRadiusGrowth * noise)) return 1;
  const double growth = std::pow(error / (kErrorBeforeRadiusGrowth * noise), kRadiusGrowthPerError);
  return std::min(growth, kMostRadiusGrowth);
}

RadiusGrowth radius_growth_of(const SpacingEstimate& spacing, const CodecOptions& options) {
  RadiusGrowth g;
  g.stop_known = true;
  if (options.radius) return g;  // the user's R, whatever the error
  g.factor = radius_growth_for_error(spacing, options.bins, options.error);
  g.stop_error = error_stopping_radius_growth(spacing, options.bins);
  return g;
}

double default_direct_error(const CodecParameters& p) {
  return std::max(kDirectErrorPerNoise * p.target_error, kDirectErrorPerRadius * p.radius);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorCode::InvalidArgument, "invalid codec parameter: " + what);
}

}  // namespace

CodecParameters derive_parameters(const SpacingEstimate& spacing,
                                  const CodecOptions& options) {
  CodecParameters p;
  p.bins = options.bins;
  require(p.bins >= 4 && p.bins <= 64, "--bins must be within 4..64");
  const double samples = static_cast<double>(p.bins) * p.bins;
  p.radius_growth = radius_growth_of(spacing, options);
  p.radius = options.radius ? *options.radius : spacing.radius_holding(samples) * p.radius_growth.factor;
  if (!options.radius && options.largest_radius && std::isfinite(p.radius) && p.radius > *options.largest_radius)
    p.radius = *options.largest_radius;
  if (!(p.radius > 0) || !std::isfinite(p.radius))
    throw Error(ErrorCode::InvalidArgument,
                "cannot derive a patch radius: the cloud has no measurable spacing "
                "(too few distinct points); give --radius");
  // Outliers: a real surface point sees ~B^2 neighbours within R, an isolated
  // one a handful. A sixteenth keeps borders and sparse scan lines.
  p.min_neighbors = options.min_neighbors ? *options.min_neighbors
                                          : std::max(4, static_cast<int>(samples / 16));
  p.seed_step = p.radius * kSeedStepPerRadius;
  // The fewest atoms default_atom_count gives; the dictionary pass sets
  // the count for the cloud's size and patches unless --atoms did.
  p.atoms = options.atoms ? *options.atoms : kDefaultAtoms;
  // A dictionary smaller than the default sparsity is used whole.
  p.sparsity = options.sparsity ? *options.sparsity : std::min(kDefaultSparsity, p.atoms);
  if (options.dictionary_bits) {
    require(*options.dictionary_bits >= 2 && *options.dictionary_bits <= 16, "--dictionary-bits must be within 2..16");
    p.dictionary_bits = *options.dictionary_bits;
  }
  p.target_error = options.error ? *options.error : measured_noise(spacing, p.radius);
  p.omp_error = kOmpErrorShare * p.target_error;
  p.coefficient_step = kCoefficientStepShare * p.target_error * std::sqrt(samples);
  p.error_bound = options.max_error.has_value();
  p.direct_error = options.max_error ? *options.max_error : default_direct_error(p);
  // A bound must survive the output's float rounding too.
  p.direct_step = direct_step_for(p.error_bound ? p.direct_error * (1 - kOutputSlack) : p.direct_error);
  p.tile_radius_scales = true;
  p.direct_sweeps = true;
  p.direct_point_fill = true;
  p.input_spacing = std::isfinite(spacing.median_nn_distance) ? spacing.median_nn_distance : 0;
  // An occupancy tree over the seed cells, where it is smaller than their
  // Morton gaps: 18 % fewer seed bytes on a 5 M point city scene, 3 to 7 %
  // on the object and street scans (docs/results.md).
  p.seed_cells_by_lattice = p.input_spacing > 0;
  p.dictionary_fits = p.seed_cells_by_lattice;
  validate_parameters(p);
  return p;
}

double radius_growth_for_error(const SpacingEstimate& spacing, int bins, std::optional<double> error) {
  return error ? growth_at(*error, growth_noise(spacing, bins)) : 1;
}

double error_stopping_radius_growth(const SpacingEstimate& spacing, int bins) {
  const double noise = growth_noise(spacing, bins);
  return grows(noise) ? noise_multiple_stopping_radius_growth() * noise : 0;
}

double most_radius_growth() { return kMostRadiusGrowth; }

double noise_multiple_stopping_radius_growth() {
  return kErrorBeforeRadiusGrowth * std::pow(kMostRadiusGrowth, 1 / kRadiusGrowthPerError);
}

double error_moving_direct_points(const CodecParameters& p) {
  if (p.error_bound || p.kept_points || p.direct_step <= 0) return std::numeric_limits<double>::infinity();
  return kDirectErrorPerRadius * p.radius / kDirectErrorPerNoise;
}

int radius_scale_for(const CodecParameters& p, double wanted, double largest) {
  if (!(wanted > 0) || !std::isfinite(wanted)) return 0;
  // An unbounded `largest` gives no room, as one below R does.
  const double room = std::isfinite(largest) ? largest : p.radius;
  const auto radius = [&](int s) { return p.radius * std::exp2(0.5 * s); };
  int s = std::clamp(static_cast<int>(std::trunc(2 * std::log2(wanted / p.radius))), kMinRadiusScale,
                     kMaxRadiusScale);
  // Tested on the radius itself, as the decoder's checks see it.
  while (s < 0 && radius(s) < p.seed_step) ++s;
  while (s > 0 && radius(s) > room) --s;
  return s;
}

CodecParameters tile_parameters(const CodecParameters& p, int radius_scale) {
  CodecParameters t = p;
  t.radius = p.radius * std::exp2(0.5 * radius_scale);
  validate_parameters(t);
  return t;
}

void validate_parameters(const CodecParameters& p) {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(p.bins >= 4 && p.bins <= 64, "bins must be within 4..64");
  require(finite_positive(p.radius), "radius must be positive");
  require(p.min_neighbors >= 1 && p.min_neighbors <= 1 << 20, "min_neighbors must be within 1..2^20");
  require(finite_positive(p.seed_step) && p.seed_step <= p.radius, "seed step must be within (0, R]");
  require(p.normal_bits >= 1 && p.normal_bits <= 12, "normal_bits must be within 1..12");
  require(p.angle_bits >= 0 && p.angle_bits <= 12, "angle_bits must be within 0..12");
  require(p.atoms >= 1 && p.atoms <= 1024, "--atoms must be within 1..1024");
  require(p.sparsity >= 1 && p.sparsity <= p.atoms, "--sparsity must be within 1..atoms");
  require(finite_positive(p.target_error), "--error must be positive");
  require(std::isfinite(p.omp_error) && p.omp_error >= 0, "omp error must be >= 0");
  require(finite_positive(p.coefficient_step), "coefficient step must be positive");
  require(p.dead_zone >= 0 && p.dead_zone < 0.5, "dead zone must be within [0, 0.5)");
  require(p.dictionary_bits >= 2 && p.dictionary_bits <= 16, "dictionary bits must be within 2..16");
  const bool no_direct_layer = p.direct_error == 0 && p.direct_step == 0 && !p.error_bound;
  require(no_direct_layer || (finite_positive(p.direct_error) && finite_positive(p.direct_step) &&
                              p.direct_step <= direct_step_for(p.direct_error) * (1 + 1e-12)),
          "--max-error must be positive (and the direct step within its bound)");
  require(!p.kept_points || (p.direct_step > 0 && p.error_bound && p.tile_radius_scales && p.direct_sweeps),
          "kept points need a direct lattice under a bound");
  require(!p.direct_point_fill || (p.direct_step > 0 && p.direct_sweeps && !p.kept_points),
          "filled direct points need a direct layer with sweeps, and resampled points");
  require(std::isfinite(p.input_spacing) && p.input_spacing >= 0 &&
              (p.input_spacing == 0 || p.kept_points || p.direct_point_fill),
          "the input's spacing must be finite and >= 0, and stored only with a point mode");
}

}  // namespace sspc::engine

namespace sspc::engine {

namespace {
constexpr std::uint32_t kParametersTagV1 = 0x31505053;  // "SPP1": no direct layer
constexpr std::uint32_t kParametersTagV2 = 0x32505053;  // "SPP2": tiles of one radius
constexpr std::uint32_t kParametersTagV3 = 0x33505053;  // "SPP3": direct points as cells only
constexpr std::uint32_t kParametersTagV4 = 0x34505053;  // "SPP4": resampled points
constexpr std::uint32_t kParametersTagV5 = 0x35505053;  // "SPP5": a point mode follows
constexpr std::uint32_t kParametersTagV6 = 0x36505053;  // "SPP6": then the input's spacing
constexpr std::uint32_t kParametersTagV7 = 0x37505053;  // "SPP7": seed cells by the lattice coder
constexpr std::uint32_t kParametersTag = 0x38505053;    // "SPP8": atoms as fits of the analytic ones
// "SPP" and a digit: a later blob, which this build does not know.
constexpr std::uint32_t kParametersTagFamily = 0x00505053;
// The point modes of an "SPP5" blob.
constexpr std::uint64_t kKeptPointsMode = 1;
constexpr std::uint64_t kFilledDirectMode = 2;  // resampled, direct points filled to the input's count

// How R follows --error in an "SPP6" blob: the rule, then the factor, then
// (for a growing R) the error from which it grows no more.
constexpr std::uint64_t kGrowthUnknown = 0;   // where R stops growing is not known
constexpr std::uint64_t kGrowthGiven = 1;     // --radius: R does not follow the error
constexpr std::uint64_t kGrowthToError = 2;   // R grows with the error up to its cap

void write_radius_growth(ByteWriter& w, const RadiusGrowth& g) {
  const std::uint64_t rule = !g.stop_known ? kGrowthUnknown : g.stop_error > 0 ? kGrowthToError : kGrowthGiven;
  w.write_varint(rule);
  w.write_f64(g.factor);
  if (rule == kGrowthToError) w.write_f64(g.stop_error);
}

RadiusGrowth read_radius_growth(ByteReader& r) {
  RadiusGrowth g;
  const std::uint64_t rule = r.read_varint();
  if (rule > kGrowthToError)
    throw Error(ErrorCode::Corrupted, "parameters blob: radius growth rule " + std::to_string(rule) + " is not one of 0, 1, 2");
  g.factor = r.read_f64();
  if (!(g.factor >= 1) || !std::isfinite(g.factor))
    throw Error(ErrorCode::Corrupted, "parameters blob: a radius growth factor must be finite and at least 1");
  g.stop_known = rule != kGrowthUnknown;
  if (rule == kGrowthToError) {
    g.stop_error = r.read_f64();
    if (!(g.stop_error > 0) || !std::isfinite(g.stop_error))
      throw Error(ErrorCode::Corrupted, "parameters blob: the error where R stops growing must be positive and finite");
  }
  return g;
}

// The input's spacing goes only after a point mode (validate_parameters).
bool stores_spacing(const CodecParameters& p) {
  return p.input_spacing > 0 && (p.kept_points || p.direct_point_fill);
}

std::uint32_t parameters_tag(const CodecParameters& p) {
  if (stores_spacing(p))
    return p.dictionary_fits ? kParametersTag : p.seed_cells_by_lattice ? kParametersTagV7 : kParametersTagV6;
  if (p.kept_points || p.direct_point_fill) return kParametersTagV5;
  if (p.direct_sweeps) return kParametersTagV4;
  return p.tile_radius_scales ? kParametersTagV3 : kParametersTagV2;
}
}

std::vector<std::uint8_t> serialize_parameters(const CodecParameters& p) {
  // Only "SPP7" says how the seeds go, and it has the fields of "SPP6".
  if (p.seed_cells_by_lattice && !stores_spacing(p))
    throw Error(ErrorCode::InvalidArgument,
                "parameters: seed cells by the lattice coder are stored with the input's spacing only");
  // And only "SPP8" says the atoms may go as fits, with the fields of "SPP7".
  if (p.dictionary_fits && !p.seed_cells_by_lattice)
    throw Error(ErrorCode::InvalidArgument,
                "parameters: atoms as fits are stored with seed cells by the lattice coder only");
  ByteWriter w;
  w.write_u32(parameters_tag(p));
  w.write_f64(p.radius);
  w.write_varint(static_cast<std::uint64_t>(p.bins));
  w.write_varint(static_cast<std::uint64_t>(p.min_neighbors));
  w.write_f64(p.seed_step);
  w.write_varint(static_cast<std::uint64_t>(p.normal_bits));
  w.write_varint(static_cast<std::uint64_t>(p.angle_bits));
  w.write_varint(static_cast<std::uint64_t>(p.atoms));
  w.write_varint(static_cast<std::uint64_t>(p.sparsity));
  w.write_f64(p.target_error);
  w.write_f64(p.omp_error);
  w.write_f64(p.coefficient_step);
  w.write_f64(p.dead_zone);
  w.write_varint(static_cast<std::uint64_t>(p.dictionary_bits));
  w.write_f64(p.direct_error);
  w.write_f64(p.direct_step);
  w.write_varint(p.error_bound ? 1 : 0);
  if (p.kept_points) w.write_varint(kKeptPointsMode);
  else if (p.direct_point_fill) w.write_varint(kFilledDirectMode);
  if (stores_spacing(p)) {
    w.write_f64(p.input_spacing);
    write_radius_growth(w, p.radius_growth);
  }
  return w.take();
}

int default_atom_count(double expected_patches) {
  // Each atom costs the file about 75 bytes, whatever the cloud; what it
  // saves grows with the patches it serves. Measured on every scan in
  // ../shared/data and two generated scenes, all with a few hundred to
  // 8,400 patches, 12 atoms gave the lowest rate at equal D2 (BD-rate
  // against 32: -3 to -17 %, +0.2 % on the generated relief; 8 lost 1 dB
  // on the single bunny scan and the relief). A 5 M point city scene of
  // 33,000 patches took 3 % more bytes for 0.16 dB less with 12 than with
  // 32: there the dictionary is 1 % of the file. One atom per thousand
  // patches joins the two.
  constexpr double kPatchesPerAtom = 1000;
  constexpr int kMostAtoms = 32;
  if (!(expected_patches > 0)) return kDefaultAtoms;
  const double atoms = std::round(expected_patches / kPatchesPerAtom);
  return static_cast<int>(std::clamp(atoms, double{kDefaultAtoms}, double{kMostAtoms}));
}

CodecParameters parse_parameters(const std::vector<std::uint8_t>& bytes) {
  ByteReader r(bytes, "parameters blob");
  const std::uint32_t tag = r.read_u32();
  if (tag != kParametersTag && tag != kParametersTagV7 && tag != kParametersTagV6 && tag != kParametersTagV5 &&
      tag != kParametersTagV4 && tag != kParametersTagV3 && tag != kParametersTagV2 && tag != kParametersTagV1) {
    const std::uint32_t digit = tag >> 24;
    if ((tag & 0x00FFFFFF) == kParametersTagFamily && digit > '8' && digit <= '9')
      throw Error(ErrorCode::VersionUnsupported, std::string("parameters blob: tag \"SPP") + static_cast<char>(digit) +
                                                     "\", from a later version of sspc");
    throw Error(ErrorCode::Corrupted, "parameters blob: unknown tag");
  }
  CodecParameters p;
  const bool spacing = tag == kParametersTag || tag == kParametersTagV7 || tag == kParametersTagV6;
  const bool point_mode = spacing || tag == kParametersTagV5;
  p.tile_radius_scales = point_mode || tag == kParametersTagV4 || tag == kParametersTagV3;
  p.direct_sweeps = point_mode || tag == kParametersTagV4;
  auto small = [&](const char* what) {
    return static_cast<int>(r.read_count(1u << 20, what));
  };
  p.radius = r.read_f64();
  p.bins = small("bins");
  p.min_neighbors = small("min_neighbors");
  p.seed_step = r.read_f64();
  p.normal_bits = small("normal_bits");
  p.angle_bits = small("angle_bits");
  p.atoms = small("atoms");
  p.sparsity = small("sparsity");
  p.target_error = r.read_f64();
  p.omp_error = r.read_f64();
  p.coefficient_step = r.read_f64();
  p.dead_zone = r.read_f64();
  p.dictionary_bits = small("dictionary_bits");
  if (tag != kParametersTagV1) {
    p.direct_error = r.read_f64();
    p.direct_step = r.read_f64();
    const auto bound = r.read_count(1, "error bound flag");
    p.error_bound = bound == 1;
  }
  if (point_mode) {
    // A mode this build does not know changes what every tile holds.
    const std::uint64_t mode = r.read_varint();
    if (mode != kKeptPointsMode && mode != kFilledDirectMode)
      throw Error(ErrorCode::VersionUnsupported,
                  "parameters blob: point mode " + std::to_string(mode) + ", which this build does not know");
    p.kept_points = mode == kKeptPointsMode;
    p.direct_point_fill = mode == kFilledDirectMode;
  }
  if (spacing) {
    p.seed_cells_by_lattice = tag == kParametersTag || tag == kParametersTagV7;
    p.dictionary_fits = tag == kParametersTag;
    p.input_spacing = r.read_f64();
    if (!(p.input_spacing > 0))
      throw Error(ErrorCode::Corrupted, "parameters blob: the input's spacing must be positive");
    p.radius_growth = read_radius_growth(r);
  }
  r.expect_end();
  try {
    validate_parameters(p);
  } catch (const Error& e) {
    throw Error(ErrorCode::Corrupted, std::string("parameters blob: ") + e.what());
  }
  return p;
}

}  // namespace sspc::engine
