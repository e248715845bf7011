#include "engine/codec/tile_encoder.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "engine/codec/cell_sequence.hpp"
#include "engine/codec/coefficient_quantizer.hpp"
#include "engine/codec/density_balance.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/direct_stream.hpp"
#include "engine/codec/sensor_locator.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "engine/geometry/local_frame.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// Tangent-plane area of a support, in units of R^2, summed over kAreaSteps
// angles: the extent at each (extent_at of its cosine and sine), taken from
// the sector centres around it, which the angles alone decide and are
// found once.
constexpr int kAreaSteps = 64;

std::array<PatchSupport::Between, kAreaSteps> area_angles() {
  std::array<PatchSupport::Between, kAreaSteps> angles;
  for (int k = 0; k < kAreaSteps; ++k) {
    const double phi = (k + 0.5) * 2 * std::numbers::pi / kAreaSteps;
    // extent_at's angle of (cos phi, sin phi), to the bit.
    double at = std::atan2(std::sin(phi), std::cos(phi));
    if (at < 0) at += 2 * std::numbers::pi;
    angles[k] = PatchSupport::centres_around(at);
  }
  return angles;
}

double support_area(const PatchSupport& support) {
  static const std::array<PatchSupport::Between, kAreaSteps> angles = area_angles();
  double sum = 0;
  for (const PatchSupport::Between& b : angles) {
    const double e = support.extent_between(b);
    sum += 0.5 * e * e;
  }
  return sum * 2 * std::numbers::pi / kAreaSteps;
}

constexpr int kMinPointsForSurface = 3;

// Whether a squared distance, as one search rounded it, lies within
// `radius` by a margin no other rounding of it could cross: another
// search's "any point within radius" then answers yes.
bool surely_within(double squared_distance, double radius) {
  constexpr double kRoundingMargin = 1e-9;
  return squared_distance <= radius * radius * (1 - kRoundingMargin);
}

// The seed whose points hold surface point q (seed_ends as in
// points_stood_for); q must be one of them.
std::size_t seed_of_surface_point(std::span<const std::size_t> seed_ends, std::uint32_t q) {
  return static_cast<std::size_t>(std::upper_bound(seed_ends.begin(), seed_ends.end(), std::size_t{q}) -
                                  seed_ends.begin());
}

// Covered means within this share of the direct error: what is left absorbs
// the rounding of float output and of another build's arithmetic.
constexpr double kCoverageMargin = 0.99;

// How far the sample of the achieved error looks for the surface, in direct
// errors: a point farther from it and not coded directly is an outlier
// left out, counted apart (SampledError::far). Farther would cost more grid
// cells per sampled point than the point's own test does.
constexpr double kSampleReach = 4;

// A patch with more than this share of its points off the input is
// refused. Measured over 0.5, 0.25 and 0.1: the smallest gave the best D2 on
// street, airborne and object scans alike (the spurious sheets went) at no
// more bits, since a refused patch's own bits are saved.
constexpr double kMisfitShare = 0.1;

// Unless the error is a bound, a point the patches miss is coded directly
// when it may belong to the data. Where outliers are too sparse to fake
// structure, that is every missed point: the points no seed covers, spread
// evenly over the tile's box, would put at most kMaxChanceNeighbours of
// them within R of a point (0.04 on a spinning LiDAR's scan, whose sparse
// far rings are data that no local test can vouch for, and whose D2 pays
// dearly for each one dropped). Where they are dense enough (10 % outliers
// in a scan's box put about 2 within R), only strong evidence, which
// scattered points almost never give:
// - the six nearest input points within R on a line (a sparse scan line, a
//   wire), or the ten nearest on a plane: six scattered points pass a plane
//   test one time in 14 (simulated), ten one time in 1,700;
// - or the point on the plane of its ten nearest others, all within R/2 (a
//   scan's density: R holds at least bins^2 points), off it by no more than
//   their thickness (3 sigma) or the direct error: a rim or a hole's edge
//   just past the patches' supports, a second layer, a post, vegetation
//   (thick, so what lies inside it passes). An outlier hovering near a
//   surface has the surface's points around it and sits off them.
constexpr std::size_t kLinePoints = 6;      // itself included
constexpr std::size_t kPlanePoints = 10;    // itself included
constexpr double kFlatness = 0.02;          // a smaller over the largest spread
constexpr std::size_t kSurfacePoints = 11;  // itself and ten others
constexpr double kSurfaceReach = 0.5;       // times R
constexpr double kSurfaceSigmas = 3;
constexpr double kMaxChanceNeighbours = 0.5;

// A missed point's nearest input points (itself first) and their squared
// distances: every test below reads a prefix of them.
struct Nearest {
  std::array<std::uint32_t, kSurfacePoints> index{};
  std::array<double, kSurfacePoints> dist_sq{};
  std::size_t found = 0;

  // Whether the first k all lie within `radius`.
  bool within(std::size_t k, double radius) const { return found >= k && dist_sq[k - 1] <= radius * radius; }
  std::span<const std::uint32_t> first(std::size_t k) const { return std::span(index).first(k); }
};

// The tests reach at most R: the nearest within R are all they need. Once
// a smaller ball holds all eleven they are the nearest within R too, and
// the grid reads fewer points for it: most missed points have company.
Nearest nearest_of(const PointHashGrid& grid, const double* p, double radius) {
  std::vector<Neighbour> found;
  for (double reach : {0.25 * radius, 0.5 * radius, radius})
    if (grid.nearest_within(p, reach, kSurfacePoints, found) >= kSurfacePoints) break;
  Nearest n;
  n.found = found.size();
  for (std::size_t j = 0; j < found.size(); ++j) {
    n.index[j] = found[j].index;
    n.dist_sq[j] = found[j].squared_distance;
  }
  return n;
}

// Spreads (ascending) of the k nearest, when all lie within R.
std::optional<Eigen::Vector3d> spreads(std::span<const double> xyz, const Nearest& n, std::size_t k,
                                       double radius) {
  if (!n.within(k, radius)) return std::nullopt;
  return principal_axes(xyz, n.first(k)).variances;
}

bool flat(const std::optional<Eigen::Vector3d>& spread, int smaller) {
  return spread && (*spread)(smaller) <= kFlatness * spread->z();
}

bool on_input_surface(std::span<const double> xyz, const Nearest& n, const double* p, double radius,
                      double tolerance) {
  if (!n.within(kSurfacePoints, kSurfaceReach * radius)) return false;
  const auto others = n.first(kSurfacePoints).subspan(1);  // the nearest is p itself
  const PrincipalAxes axes = principal_axes(xyz, others);
  if (!axes.valid) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t j : others) centroid += Eigen::Vector3d(&xyz[3 * std::size_t{j}]);
  centroid /= static_cast<double>(others.size());
  const double offset = std::abs((Eigen::Vector3d(p) - centroid).dot(axes.normal));
  return offset <= std::max(kSurfaceSigmas * std::sqrt(axes.variances.x()), tolerance);
}

// Strong evidence, cheapest tests first.
bool strong_structure(std::span<const double> xyz, const Nearest& n, const double* p, double radius,
                      double tolerance) {
  return flat(spreads(xyz, n, kLinePoints, radius), 1) || flat(spreads(xyz, n, kPlanePoints, radius), 0) ||
         on_input_surface(xyz, n, p, radius, tolerance);
}

}  // namespace

bool density_level(const PatchSamples& samples, double radius, std::int32_t& level) {
  const double area = support_area(samples.support) * radius * radius;
  if (samples.inliers < kMinPointsForSurface || !(area > 0)) return false;
  const double spacing = std::sqrt(area / samples.inliers);
  const double l = std::round(kDensitySteps * std::log2(spacing / radius));
  level = static_cast<std::int32_t>(std::clamp(l, double(kMinDensityLevel), double(kMaxDensityLevel)));
  return true;
}

TileEncoder::TileEncoder(const CodecParameters& params, const TileInput& input)
    : params_(params),
      header_(input.header),
      own_points_(std::min(input.own_points, input.grid.size())),
      memory_(input.memory),
      input_order_(input.input_order.size() == input.xyz.size() / 3 ? input.input_order
                                                                     : std::span<const std::uint32_t>{}),
      extractor_(input.xyz, input.grid, input.normals, params, input.header.origin) {}

std::size_t TileEncoder::select_seeds() {
  cells_ = extractor_.select_seeds(own_points_);
  patches_.assign(cells_.size(), SeedPatch{});
  records_.assign(cells_.size(), SeedRecord{});
  return cells_.size();
}

void TileEncoder::build_patches(std::size_t begin, std::size_t end) {
  PatchExtractor::Scratch scratch;
  for (std::size_t i = begin; i < end; ++i) {
    patches_[i] = extractor_.build(cells_[i], scratch);
    SeedRecord& r = records_[i];
    r.cell = cells_[i];
    r.frame = patches_[i].frame_code;
    r.support = patches_[i].samples.support;
    r.empty = !density_level(patches_[i].samples, params_.radius, r.density_level);
  }
}

void TileEncoder::weighted_heights(std::size_t i, Eigen::VectorXd& y) const {
  const RadialGrid& grid = extractor_.radial_grid();
  y.resize(grid.samples());
  const auto& h = patches_[i].samples.heights;
  for (int s = 0; s < grid.samples(); ++s) y(s) = grid.weight(s) * h[s];
}

std::vector<std::size_t> TileEncoder::training_patches(std::size_t max_count) const {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < patches_.size(); ++i)
    if (!records_[i].empty) candidates.push_back(i);
  const std::size_t n = std::min(max_count, candidates.size());
  const double stride = n ? static_cast<double>(candidates.size()) / n : 0;
  std::vector<std::size_t> chosen(n);
  for (std::size_t k = 0; k < n; ++k) chosen[k] = candidates[static_cast<std::size_t>(k * stride)];
  return chosen;
}

void TileEncoder::fill_training_signals(std::span<const std::size_t> chosen, std::size_t begin,
                                        std::size_t end, Eigen::MatrixXd& y) const {
  Eigen::VectorXd heights;
  for (std::size_t k = begin; k < end; ++k) {
    weighted_heights(chosen[k], heights);
    y.col(static_cast<Eigen::Index>(k)) = heights;
  }
}

Eigen::Index TileEncoder::signal_length() const { return extractor_.radial_grid().samples(); }

void TileEncoder::code_patches(const BatchOmp& omp, std::size_t begin, std::size_t end) {
  const CoefficientQuantizer quantizer(params_.coefficient_step, params_.dead_zone);
  const double k = static_cast<double>(extractor_.radial_grid().samples());
  OmpOptions options;
  options.max_atoms = params_.sparsity;
  options.target_residual_sq = k * params_.omp_error * params_.omp_error;
  OmpWorkspace workspace;
  SparseCode code;
  Eigen::VectorXd y;
  for (std::size_t i = begin; i < end; ++i) {
    if (records_[i].empty) continue;
    weighted_heights(i, y);
    records_[i].code = quantized_patch_code(omp, y, options, quantizer, code, workspace);
  }
}

std::vector<DirectCell> TileEncoder::direct_point_cells() const {
  std::vector<DirectCell> cells;
  if (params_.direct_step <= 0) return cells;
  const DirectLattice lattice(header_, params_.direct_step);
  for (std::size_t i = 0; i < direct_.size(); ++i)
    if (direct_[i]) cells.push_back(lattice.cell_of(&extractor_.points()[3 * i]));
  return cells;
}

std::vector<DirectCell> TileEncoder::direct_cells_in_input_order(const std::vector<DirectCell>& point_cells,
                                                                 const std::vector<DirectCell>& canonical) const {
  if (input_order_.empty()) return {};
  std::vector<std::uint32_t> places;
  places.reserve(point_cells.size());
  for (std::size_t i = 0; i < direct_.size(); ++i)
    if (direct_[i]) places.push_back(input_order_[i]);
  return cells_in_order(point_cells, places, canonical, window_of(canonical));
}

std::vector<DirectCell> TileEncoder::direct_cells(std::vector<DirectCell> cells) const {
  const DirectWindow window = window_of(cells);
  if (window.depth > kMaxDirectDepth) {
    if (!params_.error_bound) return {};  // a scatter that wide is outliers: leave it out
    char bound[32];
    std::snprintf(bound, sizeof bound, "%g", params_.direct_error);
    throw Error(ErrorCode::InvalidArgument,
                std::string("--max-error ") + bound +
                    " is too fine for the points this tile must code directly (they span over 2^21 "
                    "steps): give a larger --max-error, fewer --tile-points, or --keep-points without --max-error to keep "
                    "a LAS or LAZ input's points exactly");
  }
  canonical_order(cells, window);
  if (cells.size() > kMaxDirectPointsPerTile)
    throw Error(ErrorCode::LimitExceeded, "a tile holds more direct points than the format allows; "
                                          "give fewer --tile-points");
  return cells;
}

std::vector<double> TileEncoder::direct_positions() const {
  std::vector<double> xyz;
  for (std::size_t i = 0; i < direct_.size(); ++i)
    if (direct_[i]) xyz.insert(xyz.end(), &extractor_.points()[3 * i], &extractor_.points()[3 * i + 3]);
  return xyz;
}

void TileEncoder::start_reconstruction(const Eigen::MatrixXd& dictionary, const PieceRunner& run) {
  reconstruction_ = std::make_unique<PatchReconstruction>(params_, dictionary, header_, records_);
  refused_.assign(records_.size(), 0);
  direct_.assign(own_points_, 0);
  if (params_.direct_step > 0) nearest_surface_.assign(own_points_, kNoSurfacePoint);
  if (params_.direct_step > 0) well_covered_.assign(own_points_, 0);
  stays_covered_.clear();
  own_in_cell_order_.clear();
  own_in_cell_order_.reserve(own_points_);
  for (const std::uint32_t i : extractor_.grid().cell_order())
    if (i < own_points_) own_in_cell_order_.push_back(i);
  if (params_.direct_step > 0)
    input_index_ = std::make_unique<RadiusIndex>(extractor_.points(), params_.direct_error, run, memory_);
}

void TileEncoder::judge_patch(std::size_t i, std::span<const double> points) {
  if (params_.direct_step <= 0 || points.empty()) return;
  const std::size_t n = points.size() / 3;
  const double most_far = kMisfitShare * static_cast<double>(n);
  // The count stops once it decides: past most_far, or too few points left
  // to pass it.
  std::size_t far = 0;
  RadiusIndex::QueryCache cache;  // a patch's points lie a lattice step apart
  for (std::size_t k = 0; k < n; ++k) {
    far += !input_index_->any_within(&points[3 * k], params_.direct_error, cache);
    if (static_cast<double>(far) > most_far || static_cast<double>(far + (n - k - 1)) <= most_far) break;
  }
  if (static_cast<double>(far) > most_far) {
    refused_[i] = 1;
    reconstruction_->silence(i);
  }
}

bool TileEncoder::any_refused() const {
  return std::find(refused_.begin(), refused_.end(), 1) != refused_.end();
}

void TileEncoder::rebuild_patches(std::size_t begin, std::size_t end) {
  reconstruction_->rebuild_patches(begin, end);
}

void TileEncoder::prepare_sampling() { reconstruction_->prepare_sampling(); }

void TileEncoder::sample_surface(std::size_t i, std::vector<double>& xyz,
                                 std::vector<std::uint32_t>* lattice_index) const {
  reconstruction_->sample(i, xyz, lattice_index);
}

SilencedCompetitors TileEncoder::refused_competitors() const {
  return reconstruction_->silenced_competitors(refused_);
}

void TileEncoder::resample_surface(std::size_t i, const SilencedCompetitors& refused,
                                   const SurfaceSampler::EarlierPoints& earlier, std::vector<double>& xyz) const {
  reconstruction_->resample(i, refused.of(i), earlier, xyz);
}

void TileEncoder::set_surface(std::span<const std::span<const double>> parts, const PieceRunner& run) {
  // Judging is over: the input's index goes, and the surface lives on only
  // in its own index.
  input_index_.reset();
  // The surface before the balance goes before its successor is built: two
  // copies of the surface's points would be resident at once.
  surface_index_.reset();
  if (params_.direct_step > 0)
    surface_index_ = std::make_unique<RadiusIndex>(parts, params_.direct_error, run, memory_);
  const std::size_t stride = SampledError::kErrorSampleStride;
  sampled_distance_.assign(params_.direct_step > 0 ? (own_points_ + stride - 1) / stride : 0,
                           std::numeric_limits<double>::infinity());
  keep_every_miss_ = uncovered_points_nearby() <= kMaxChanceNeighbours;
}

double TileEncoder::uncovered_points_nearby() const {
  const std::span<const double> xyz = extractor_.points();
  if (own_points_ == 0) return 0;
  std::array<double, 3> lo, hi;
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = xyz[a];
  for (std::size_t i = 0; i < own_points_; ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xyz[3 * i + a]);
      hi[a] = std::max(hi[a], xyz[3 * i + a]);
    }
  const double r = params_.radius;
  // The box grown by R, so that a flat or linear tile still has a volume.
  const double volume = (hi[0] - lo[0] + 2 * r) * (hi[1] - lo[1] + 2 * r) * (hi[2] - lo[2] + 2 * r);
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return static_cast<double>(uncovered_points()) * ball / volume;
}

void TileEncoder::find_nearest_surface(std::size_t begin, std::size_t end) {
  if (!surface_index_ || nearest_surface_.empty()) return;
  const std::span<const double> xyz = extractor_.points();
  const double covered = kCoverageMargin * params_.direct_error;
  RadiusIndex::QueryCache cache;  // the points walked in cell order
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = own_in_cell_order_[k];
    const std::optional<Neighbour> nearest = surface_index_->nearest_within(&xyz[3 * i], covered, cache);
    nearest_surface_[i] = nearest ? nearest->index : kNoSurfacePoint;
    well_covered_[i] = nearest && surely_within(nearest->squared_distance, covered);
  }
}

std::vector<std::uint8_t> TileEncoder::balance_density(std::span<const std::size_t> seed_ends) {
  std::vector<std::uint8_t> changed(records_.size(), 0);
  if (nearest_surface_.empty()) return changed;
  const std::vector<std::size_t> stands_for = points_stood_for(seed_ends, nearest_surface_);
  for (std::size_t i = 0; i < records_.size(); ++i) {
    SeedRecord& r = records_[i];
    if (r.empty || refused_[i]) continue;
    const std::size_t emitted = seed_ends[i] - (i > 0 ? seed_ends[i - 1] : 0);
    const std::int32_t level = balanced_density_level(r.density_level, emitted, stands_for[i]);
    changed[i] = level != r.density_level;
    r.density_level = level;
  }
  // The seeds that kept their level keep their points (they are not
  // sampled again), so a point well within the direct error of one of
  // them is covered by the final surface too.
  stays_covered_.assign(own_points_, 0);
  for (std::size_t p = 0; p < own_points_; ++p)
    stays_covered_[p] = well_covered_[p] && !changed[seed_of_surface_point(seed_ends, nearest_surface_[p])];
  nearest_surface_ = {};
  well_covered_ = {};
  return changed;
}

void TileEncoder::find_direct_points(std::size_t begin, std::size_t end) {
  if (params_.direct_step <= 0) return;
  const std::span<const double> xyz = extractor_.points();
  const double covered = kCoverageMargin * params_.direct_error;
  RadiusIndex::QueryCache cache;  // the points walked in cell order
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = own_in_cell_order_[k];
    const double* p = &xyz[3 * i];
    if (i % SampledError::kErrorSampleStride == 0) {
      // Distinct slots per sampled point: ranges run in parallel.
      const double reach = kSampleReach * params_.direct_error;
      const std::optional<Neighbour> nearest = surface_index_->nearest_within(p, reach);
      sampled_distance_[i / SampledError::kErrorSampleStride] =
          nearest ? std::sqrt(nearest->squared_distance) : std::numeric_limits<double>::infinity();
    }
    if (!stays_covered_.empty() && stays_covered_[i]) continue;
    if (surface_index_->any_within(p, covered, cache)) continue;
    if (params_.error_bound || keep_every_miss_) {
      direct_[i] = 1;
      continue;
    }
    const Nearest n = nearest_of(extractor_.grid(), p, params_.radius);
    direct_[i] = strong_structure(xyz, n, p, params_.radius, params_.direct_error);
  }
}

SampledError TileEncoder::sampled_error(bool direct_kept) const {
  SampledError e;
  if (sampled_distance_.empty()) return e;
  e.far_distance = kSampleReach * params_.direct_error;
  const DirectLattice lattice(header_, params_.direct_step);
  const std::span<const double> xyz = extractor_.points();
  for (std::size_t k = 0; k < sampled_distance_.size(); ++k) {
    const std::size_t i = k * SampledError::kErrorSampleStride;
    double d = sampled_distance_[k];
    if (direct_kept && direct_[i]) {
      double at[3];
      lattice.position(lattice.cell_of(&xyz[3 * i]), at);
      const double dx = xyz[3 * i] - at[0], dy = xyz[3 * i + 1] - at[1], dz = xyz[3 * i + 2] - at[2];
      d = std::min(d, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    if (!(d <= e.far_distance)) {
      ++e.far;
      continue;
    }
    ++e.samples;
    e.squared_sum += d * d;
    e.max = std::max(e.max, d);
  }
  return e;
}

EncodedTile TileEncoder::finish(const PieceRunner& run, bool keep_direct) {
  surface_index_.reset();  // every point is judged
  own_in_cell_order_ = {};
  stays_covered_ = {};
  // Seeds without points neither emit nor compete: leaving them out decodes
  // to the same points.
  std::vector<DirectCell> point_cells = direct_point_cells();
  TileContent content = TileContent::of({}, direct_cells(point_cells));
  // A scatter left out as outliers stands for nothing.
  if (!content.direct.empty()) content.direct_input_points = point_cells.size();
  // The input's order is tried only where most of the tile's points go
  // directly: between direct points that patches' points separate, it
  // carries little (the city's misses at the default, 8 % of its points,
  // never code smaller so).
  if (params_.direct_sweeps && content.direct.size() >= kMinSequenceCells && 2 * point_cells.size() >= own_points_)
    content.direct_in_input_order = direct_cells_in_input_order(point_cells, content.direct);
  // Too few cells (or none kept) leave nothing a sweep could win. Sweeps
  // are tried around the file's origin in the tile that holds it (a frame
  // in its sensor's own coordinates), and around wherever the tile's points
  // place a sensor.
  if (params_.direct_sweeps && content.direct.size() >= kMinSweepPoints) {
    std::vector<double> xyz = direct_positions();
    if (header_.contains(kSensorOrigin.data())) content.sensors.push_back({kSensorOrigin, {}});
    if (const std::optional<SensorPose> located = locate_sensor(xyz)) content.sensors.push_back(*located);
    if (!content.sensors.empty()) {
      content.direct_xyz = std::move(xyz);
      content.direct_point_cells = std::move(point_cells);
    }
  }
  for (std::size_t i = 0; i < records_.size(); ++i)
    if (!records_[i].empty && !(i < refused_.size() && refused_[i])) content.records.push_back(records_[i]);
  EncodedTile tile = encode_tile_streams(content, params_, run);
  tile.achieved = sampled_error(!content.direct.empty());
  // The cells are in the canonical order of their window, the one the
  // decoder reads them back in.
  if (keep_direct && tile.direct_cells_only) {
    tile.direct.emplace();
    stored_direct_points(header_, params_.direct_step,
                         tile.direct_in_input_order ? content.direct_in_input_order : content.direct, {},
                         tile.direct_filled, *tile.direct, run);
  }
  ByteWriter w;
  write_tile_header(w, header_, tile_header_layout(params_));
  w.write_bytes(tile.payload);
  tile.payload = w.take();
  return tile;
}

}  // namespace sspc::engine
