#pragma once
// Every parameter the decoder needs, stored once per container (parameters
// blob, docs/format.md), plus how defaults follow from the data.
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/geometry/spacing_estimator.hpp"

namespace sspc::engine {

inline constexpr int kDefaultAtoms = 12;
inline constexpr int kDefaultSparsity = 8;

// How far a larger --error still widens R (derive_parameters). Stored from
// parameters "SPP6" on (docs/format.md); parameters parsed from an older
// blob have stop_known false.
struct RadiusGrowth {
  // R over the density's radius (about bins^2 points per patch) that
  // --error asked for (radius_growth_for_error); 1 with --radius. Each tile
  // of a tiled file grows its own density's radius as much.
  double factor = 1;
  // Whether stop_error is known: not for parameters parsed from a blob
  // before "SPP6", nor under the surface rule short of its most half
  // octaves (streaming/dictionary_pass.cpp).
  bool stop_known = false;
  // The --error from which a larger one widens R no more: where factor
  // reaches its cap (error_stopping_radius_growth); 0 when R does not
  // follow the error (--radius).
  double stop_error = 0;
};

struct CodecParameters {
  double radius = 0;            // R, file units
  int bins = 16;                // Nbins: B x B samples per patch
  int min_neighbors = 16;       // fewer points within R: never a seed
  double seed_step = 0;         // quantization step of seed positions
  int normal_bits = 4;          // per hemi-octahedral axis
  int angle_bits = 0;           // in-plane angle of t1 over [0, pi)
  int atoms = kDefaultAtoms;    // dictionary size
  int sparsity = kDefaultSparsity;  // most atoms per patch
  double target_error = 0;      // E: accuracy asked for, file units
  double omp_error = 0;         // RMS residual where OMP stops
  double coefficient_step = 0;  // scalar quantizer step of coefficients
  double dead_zone = 0.2;       // rounding offset taken off |c| / step
  int dictionary_bits = 7;      // atom sample precision
  // Direct layer: input points farther than direct_error from the patches'
  // surface are coded on a lattice of direct_step. 0: no direct layer (the
  // parameters of containers before version 3).
  double direct_error = 0;
  double direct_step = 0;
  // Whether direct_error binds every input point (--max-error) or only
  // those with neighbours enough not to be outliers.
  bool error_bound = false;
  // Whether every tile head carries its own radius scale (parameters
  // "SPP3", container version 4; docs/format.md).
  bool tile_radius_scales = false;
  // Whether a tile's direct points may go as a sensor's sweeps instead of
  // lattice cells (parameters "SPP4", container version 5; needs
  // tile_radius_scales).
  bool direct_sweeps = false;
  // Whether every input point is decoded once, on the direct lattice, with
  // no patches (`--keep-points`, parameters "SPP5"; engine/codec/
  // kept_points.hpp): the tiles then carry kept-point payloads.
  bool kept_points = false;
  // Whether a tile's direct head also states how many more input points its
  // direct stream stands for than it codes (a lattice cell holds every
  // point that falls in it, a sweep drops the points next to the one
  // before), and the decoder puts that many more among the direct points,
  // so that the output keeps the input's density there too (parameters
  // "SPP5", point mode 2; needs direct_sweeps, not with kept_points).
  bool direct_point_fill = false;
  // The input's median distance from a point to its nearest other one, as
  // the encoder measured it (parameters "SPP6"): the unit of a decode at
  // another spacing (output_sampling.hpp). 0: not stored (files before it,
  // and kept points).
  double input_spacing = 0;
  RadiusGrowth radius_growth;  // stored with the input's spacing ("SPP6")
  // Whether the tiles code their seed cells with the lattice point coder
  // (engine/coding/lattice_point_coder.hpp: an occupancy tree or Morton
  // gaps, the smaller), not as Morton gaps alone (parameters "SPP7", which
  // has the fields of "SPP6": written only with the input's spacing).
  bool seed_cells_by_lattice = false;
  // Whether the dictionary blob may code an atom as its fit of the analytic
  // atoms plus residuals (engine/codec/dictionary_codec.hpp, layout
  // WithFits; parameters "SPP8", which has the fields of "SPP7": written
  // only with seed cells by the lattice coder).
  bool dictionary_fits = false;
};

// What the user may set; unset values follow from the data.
struct CodecOptions {
  std::optional<double> radius;
  int bins = 16;
  std::optional<int> atoms;
  std::optional<int> sparsity;
  // Unset: the dictionary pass chooses it (engine/codec/dictionary_precision.hpp).
  std::optional<int> dictionary_bits;
  std::optional<double> error;
  std::optional<int> min_neighbors;
  std::optional<double> max_error;  // a bound on every input point's error
  // A default R is held at most this (the halo a tiled input's buckets were
  // made with); its growth factor stays the error's.
  std::optional<double> largest_radius;
};

CodecParameters derive_parameters(const SpacingEstimate& spacing,
                                  const CodecOptions& options);

// How much larger than the density's radius (about bins^2 points per
// patch) the default radius is at accuracy `error` over a surface of this
// spacing: 1 without an error or up to kErrorBeforeRadiusGrowth x the noise
// (the error the default takes), then as the square root of the error past
// it, up to kMostRadiusGrowth (8). A patch's fixed cost (seed, frame, support,
// density) does not fall with the error, its coefficients do: with R held,
// the rate stops falling once they are few.
double radius_growth_for_error(const SpacingEstimate& spacing, int bins, std::optional<double> error);

// The --error from which radius_growth_for_error is at its cap: its
// inverse there. 0 for a spacing whose noise gives no growth.
double error_stopping_radius_growth(const SpacingEstimate& spacing, int bins);

// The cap of radius_growth_for_error, and the multiple of the measured
// noise at which it is reached (for what a file from before "SPP6", which
// stores neither the noise nor the growth, can still say).
double most_radius_growth();
double noise_multiple_stopping_radius_growth();

// The largest dictionary for a cloud expected to hold `expected_patches`
// patches: 12 up to 12,000 patches, one more per thousand, 32 from 32,000.
// Unless --atoms is given, the dictionary pass may take fewer
// (engine/codec/dictionary_size.hpp).
int default_atom_count(double expected_patches);

// The parameters of a tile whose patch radius is R * 2^(radius_scale / 2).
// Throws InvalidArgument when that radius is below the seed step.
CodecParameters tile_parameters(const CodecParameters& p, int radius_scale);

// The radius scale (engine/codec/tile_header.hpp) of a tile whose own
// density asks for `wanted` where the container has p.radius: whole half
// octaves toward it, none while it is within a factor of sqrt(2), never
// past `largest` (the halo its neighbourhoods were bucketed with) nor below
// the seed step. 0 when `wanted` is not a positive finite radius.
int radius_scale_for(const CodecParameters& p, double wanted, double largest);

// The --error at and above which the default direct distance, max(4 E,
// R/8), follows the error rather than the radius: below it a larger
// --error leaves the points coded directly as they are. Infinite for a
// bound (--max-error) or kept points, whose direct distance no --error moves.
double error_moving_direct_points(const CodecParameters& p);

// Checks ranges; throws sspc::Error(InvalidArgument) naming the parameter.
void validate_parameters(const CodecParameters& p);

std::vector<std::uint8_t> serialize_parameters(const CodecParameters& p);
// Throws Corrupted / LimitExceeded for bytes that are not a valid set.
CodecParameters parse_parameters(const std::vector<std::uint8_t>& bytes);

}  // namespace sspc::engine
