#include "engine/codec/surface_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "error/error.hpp"

namespace sspc::engine {

namespace {
// Blend weight of a patch at tangent distance rho: 1 at its seed, falling
// to 0 at its rim so that nothing steps where a patch stops. Broad weights
// averaging several overlapping patches measured better than peaked ones
// (each patch carries its own fitting error).
double rim_weight(double rho_sq, double radius) {
  return std::sqrt(std::max(0.0, 1 - rho_sq / (radius * radius)));
}

// Relative to the values compared: far above their rounding, far below
// the share of a tolerance any point comes that near to.
constexpr double kBoundSlack = 1e-9;

double polar_angle(double u, double v) {
  const double phi = std::atan2(v, u);
  return phi < 0 ? phi + 2 * std::numbers::pi : phi;
}
}  // namespace

// contains_polar() holds a point within the least sector extent whatever
// its angle and none beyond the largest (the extent between sector
// centres is a mean of two, rounded).
SurfaceSampler::SupportReach SurfaceSampler::support_reach(const PatchSupport& support, double radius) {
  if (support.full()) return {radius, radius};
  const auto [least, most] = std::minmax_element(support.extent.begin(), support.extent.end());
  const double unit = radius / PatchSupport::kLevels;
  return {*least * unit * (1 - kBoundSlack), *most * unit * (1 + kBoundSlack)};
}

SurfaceSampler::SurfaceSampler(std::span<const DecodedPatch> patches,
                               const RadialGrid& grid, double sheet_tolerance)
    : patches_(patches),
      grid_(grid),
      radius_(grid.radius()),
      tolerance_(sheet_tolerance),
      bounds_(grid) {
  origins_.resize(3 * patches.size());
  for (std::size_t s = 0; s < patches.size(); ++s)
    for (int a = 0; a < 3; ++a) origins_[3 * s + a] = patches[s].frame.origin[a];
  const PointKdTree tree(origins_);
  std::vector<std::pair<std::uint32_t, double>> found;
  near_offsets_.assign(1, 0);
  for (std::size_t s = 0; s < patches.size(); ++s) {
    tree.radius_search(&origins_[3 * s], 2 * radius_, found);
    std::sort(found.begin(), found.end());
    for (const auto& [c, d] : found)
      if (c != s) near_.push_back(c);
    near_offsets_.push_back(static_cast<std::uint32_t>(near_.size()));
  }
  bands_.resize(patches.size() * bounds_stride());
  bounded_.assign(patches.size(), 0);
  bound_emitting();
  choose_candidates();
}

SurfaceSampler::SurfaceSampler(const SurfaceSampler& earlier, std::span<const DecodedPatch> patches)
    : patches_(patches),
      grid_(earlier.grid_),
      radius_(earlier.radius_),
      tolerance_(earlier.tolerance_),
      lattices_(earlier.lattices_),
      origins_(earlier.origins_),
      near_offsets_(earlier.near_offsets_),
      near_(earlier.near_),
      bounds_(earlier.grid_),
      bands_(earlier.bands_),
      bounded_(earlier.bounded_) {
  if (patches.size() != earlier.patches_.size())
    throw Error(ErrorCode::Internal, "SurfaceSampler: the earlier sampler was over other patches");
  bound_emitting();
  choose_candidates();
}

void SurfaceSampler::bound_emitting() {
  const std::size_t stride = bounds_stride();
  for (std::size_t s = 0; s < patches_.size(); ++s) {
    if (!patches_[s].emits || bounded_[s]) continue;  // never projected onto, or done
    const std::span<HeightBounds::Range> block = std::span(bands_).subspan(s * stride, stride);
    const SupportReach reach = support_reach(patches_[s].support, radius_);
    block[0] = {reach.inner, reach.outer};
    bounds_.bands(patches_[s].heights, block.subspan(1));
    bounded_[s] = 1;
  }
}

void SurfaceSampler::choose_candidates() {
  candidate_offsets_.assign(1, 0);
  for (std::size_t s = 0; s < patches_.size(); ++s) {
    for (std::uint32_t k = near_offsets_[s]; k < near_offsets_[s + 1]; ++k) {
      const std::uint32_t c = near_[k];
      if (!patches_[c].emits) continue;
      candidates_.push_back(c);
      candidate_origins_.insert(candidate_origins_.end(), &origins_[3 * c], &origins_[3 * c] + 3);
    }
    candidate_offsets_.push_back(static_cast<std::uint32_t>(candidates_.size()));
  }
}

SurfaceSampler::InFrame SurfaceSampler::in_frame(std::size_t c, const Eigen::Vector3d& q) const {
  const LocalFrame& frame = patches_[c].frame;
  InFrame at;
  at.d = q - frame.origin;
  at.u = at.d.dot(frame.t1);
  at.v = at.d.dot(frame.t2);
  at.rho = std::sqrt(at.u * at.u + at.v * at.v);
  return at;
}

bool SurfaceSampler::project(std::size_t c, const InFrame& at, Projection& out) const {
  const DecodedPatch& patch = patches_[c];
  const double u = at.u, v = at.v, rho = at.rho;
  const double phi = polar_angle(u, v);
  if (!patch.support.contains_polar(rho, phi, radius_)) return false;
  const double h = grid_.interpolate_polar(patch.heights, rho, phi);
  if (std::abs(h - at.d.dot(patch.frame.n)) > tolerance_) return false;
  out.position = patch.frame.to_global(u, v, h);
  out.weight = rim_weight(u * u + v * v, radius_);
  return true;
}

SurfaceSampler::Verdict SurfaceSampler::height_verdict(const HeightBounds::Range& range, double offset) const {
  // The margin is far above what the interpolation and the difference round
  // by (ulps of these values); infinite bounds decide nothing.
  const double margin = kBoundSlack * (std::abs(range.lo) + std::abs(range.hi) + std::abs(offset) + tolerance_);
  if (range.hi < offset - tolerance_ - margin || range.lo > offset + tolerance_ + margin) return Verdict::Off;
  if (range.lo >= offset - tolerance_ + margin && range.hi <= offset + tolerance_ - margin) return Verdict::On;
  return Verdict::Unsure;
}

SurfaceSampler::Verdict SurfaceSampler::verdict(std::size_t c, const InFrame& at) const {
  if (at.rho > radius_) return Verdict::Off;  // as contains_polar() has it
  const int band = grid_.band_of(at.rho);
  if (band < 0) return Verdict::Unsure;
  const HeightBounds::Range* block = &bands_[c * bounds_stride()];
  const HeightBounds::Range& wide = block[1 + band];
  const double offset = at.d.dot(patches_[c].frame.n);
  Verdict height = height_verdict(wide, offset);
  // The centre disc is a small share; a band's rings with a height that is
  // not finite have infinite bounds.
  if (height == Verdict::Unsure && band > 0 && std::isfinite(wide.hi - wide.lo))
    height = height_verdict(bounds_.near(patches_[c].heights, band, at.u, at.v), offset);
  if (height != Verdict::On) return height;
  const HeightBounds::Range& reach = block[0];  // inner, outer
  if (at.rho <= reach.lo) return Verdict::On;
  if (at.rho > reach.hi) return Verdict::Off;
  return Verdict::Unsure;
}

bool SurfaceSampler::lands_on(std::size_t c, const Eigen::Vector3d& q) const {
  const InFrame at = in_frame(c, q);
  const Verdict v = verdict(c, at);
  if (v != Verdict::Unsure) return v == Verdict::On;
  Projection p;
  return project(c, at, p);
}

void SurfaceSampler::competitors_near_row(std::size_t s, double v, WalkState& state) const {
  // A point of the row lies at (u, v, h) in s's frame with |u| within the
  // disc's chord at v, so its squared distance to a seed at (wu, wv, wn) is
  // at least (|wu| less the half chord)² + (v - wv)², whatever h. A
  // competitor this bound puts beyond R (by a margin far above the frames'
  // and coordinates' rounding) is one owns() would find beyond R at every
  // point of the row; the others keep their order.
  constexpr double kRowSlack = 1e-4;
  const LocalFrame& frame = patches_[s].frame;
  const double half_chord = std::sqrt(std::max(0.0, radius_ * radius_ - v * v)) * (1 + kRowSlack);
  const double limit = radius_ * radius_ * (1 + kRowSlack);
  state.row.clear();
  for (std::uint32_t k = candidate_offsets_[s]; k < candidate_offsets_[s + 1]; ++k) {
    const double* o = &candidate_origins_[3 * static_cast<std::size_t>(k)];
    const Eigen::Vector3d w = Eigen::Vector3d(o[0], o[1], o[2]) - frame.origin;
    const double du = std::max(0.0, std::abs(w.dot(frame.t1)) - half_chord);
    const double dv = v - w.dot(frame.t2);
    if (du * du + dv * dv <= limit) state.row.push_back(k);
  }
  state.row_v = v;
  state.row_known = true;
}

bool SurfaceSampler::owns(std::size_t s, const Eigen::Vector3d& q, double v, bool with_blend, WalkState& state) const {
  const double own_sq = (q - patches_[s].frame.origin).squaredNorm();
  const double r_sq = radius_ * radius_;
  const std::uint32_t first = candidate_offsets_[s], last = candidate_offsets_[s + 1];
  // From the candidates' own copy of their seeds: a competitor farther than
  // R from q is ruled out without reading its patch.
  const auto squared_distance = [&](std::uint32_t k) {
    const double* o = &candidate_origins_[3 * static_cast<std::size_t>(k)];
    return (q - Eigen::Vector3d(o[0], o[1], o[2])).squaredNorm();
  };
  const auto nearer = [&](std::uint32_t k, double dc) {
    return (dc < own_sq) | ((dc == own_sq) & (candidates_[k] < s));
  };
  // Ownership first: most lattice points of a patch are some nearer
  // patch's, and blending them would be wasted. s loses q when any nearer
  // competitor within R projects there: the answer is the same in any
  // order of asking (a projection changes nothing), so the one that took
  // the point before is asked first.
  std::uint32_t& last_owner = state.last_owner;
  const bool hinted = last_owner >= first && last_owner < last;
  if (hinted) {
    const double dc = squared_distance(last_owner);
    if (dc <= r_sq && nearer(last_owner, dc) && lands_on(candidates_[last_owner], q)) return false;
  }
  // Past the hint the competitors within R are sorted, in their order,
  // into the nearer (which may take q) and the others (which may blend it),
  // without a branch each: whether a seed is near is a coin toss from one
  // competitor to the next.
  if (!state.row_known || state.row_v != v) competitors_near_row(s, v, state);
  std::vector<std::uint32_t>& closer = state.closer;
  std::vector<std::uint32_t>& farther = state.farther;
  closer.resize(state.row.size());
  farther.resize(state.row.size());
  std::size_t closer_count = 0, farther_count = 0;
  for (const std::uint32_t k : state.row) {
    const double dc = squared_distance(k);
    const bool within = dc <= r_sq, near = nearer(k, dc);
    closer[closer_count] = k;
    closer_count += within & near;
    farther[farther_count] = k;
    farther_count += within & !near;
  }
  for (std::size_t j = 0; j < closer_count; ++j) {
    const std::uint32_t k = closer[j];
    if (!(hinted && k == last_owner) && lands_on(candidates_[k], q)) {
      last_owner = k;
      return false;
    }
  }
  if (!with_blend) return true;
  // The blend needs each height itself.
  Projection p;
  for (std::size_t j = 0; j < farther_count; ++j) {
    const std::uint32_t c = candidates_[farther[j]];
    if (project(c, in_frame(c, q), p)) state.blend.push_back(p);
  }
  return true;
}

SurfaceSampler::Lattice SurfaceSampler::make_lattice(double spacing, const std::array<double, 2>& shift) const {
  Lattice lattice{spacing, shift, {}};
  const bool shifted = shift[0] != 0 || shift[1] != 0;
  const int m = static_cast<int>(radius_ / spacing) + (shifted ? 1 : 0);
  const double r_sq = radius_ * radius_;
  for (int j = -m; j <= m; ++j) {
    const double v = (j + shift[1]) * spacing;
    for (int i = -m; i <= m; ++i) {
      const double u = (i + shift[0]) * spacing;
      if (u * u + v * v > r_sq) continue;
      const double rho = std::sqrt(u * u + v * v);
      const double phi = polar_angle(u, v);
      lattice.points.push_back({u, v, rho, phi, grid_.stencil(rho, phi)});
    }
  }
  return lattice;
}

void SurfaceSampler::add_lattice(double spacing, const std::array<double, 2>& shift) {
  // Finer lattices (a decoded file may ask for R/256) are built per patch
  // as they come, so the cache stays small whatever the input declares.
  constexpr double kMaxCachedSteps = 48;
  if (!(radius_ / spacing <= kMaxCachedSteps)) return;
  for (const Lattice& l : lattices_)
    if (l.spacing == spacing && l.shift == shift) return;
  lattices_.push_back(make_lattice(spacing, shift));
}

template <class Emit>
void SurfaceSampler::walk(std::size_t s, double spacing, const std::array<double, 2>& shift, Emit&& emit) const {
  const Lattice* lattice = nullptr;
  for (const Lattice& l : lattices_)
    if (l.spacing == spacing && l.shift == shift) lattice = &l;
  Lattice own;
  if (!lattice) {
    own = make_lattice(spacing, shift);
    lattice = &own;
  }
  const DecodedPatch& patch = patches_[s];
  for (std::size_t k = 0; k < lattice->points.size(); ++k) {
    const LatticePoint& p = lattice->points[k];
    if (!patch.support.contains_polar(p.rho, p.phi, radius_)) continue;
    const double h = grid_.apply(patch.heights, p.stencil);
    emit(static_cast<std::uint32_t>(k), p.u, p.v, patch.frame.to_global(p.u, p.v, h));
  }
}

bool SurfaceSampler::consolidate(std::size_t s, double u, double v, const Eigen::Vector3d& q, WalkState& state,
                                 Eigen::Vector3d& out) const {
  std::vector<Projection>& blend = state.blend;
  blend.clear();
  if (!owns(s, q, v, true, state)) return false;
  double wsum = rim_weight(u * u + v * v, radius_);
  Eigen::Vector3d sum = wsum * q;
  for (const Projection& p : blend) {
    sum += p.weight * p.position;
    wsum += p.weight;
  }
  out = wsum > 0 ? Eigen::Vector3d(sum / wsum) : q;
  return true;
}

void SurfaceSampler::sample(std::size_t s, double spacing, std::vector<double>& xyz,
                            const std::array<double, 2>& shift, std::vector<std::uint32_t>* lattice_index) const {
  WalkState state;
  Eigen::Vector3d out;
  walk(s, spacing, shift, [&](std::uint32_t k, double u, double v, const Eigen::Vector3d& q) {
    if (!consolidate(s, u, v, q, state, out)) return;
    xyz.insert(xyz.end(), {out.x(), out.y(), out.z()});
    if (lattice_index) lattice_index->push_back(k);
  });
}

void SurfaceSampler::resample(std::size_t s, double spacing, const std::array<double, 2>& shift,
                              std::span<const std::uint32_t> silenced, const EarlierPoints& earlier,
                              std::vector<double>& xyz, std::vector<std::uint32_t>* lattice_index) const {
  // Why a lattice point farther than R from every silenced seed keeps its
  // earlier point, to the bit: the walk to it (lattice, support, heights)
  // is patch s's own and unchanged. owns() reads a competitor c only where
  // |q - seed of c|² <= R² (in both its loops), and then only c's frame,
  // heights and support, which silencing leaves alone. This sampler's
  // competitors of s are the earlier one's less the silenced, in the same
  // (index) order, since both come from the same seeds. So at such a point
  // both samplers run the same projections in the same order: the same
  // ownership, the same blend summed in the same order, the same point.
  // The test below has a margin over R² so that a rounding of the distance
  // other than owns()'s (a fused multiply-add) cannot call far what owns()
  // reads as near; a point near by the margin only is sampled again.
  constexpr double kNearMargin = 1e-9;
  const double near_sq = radius_ * radius_ * (1 + kNearMargin);
  std::vector<Eigen::Vector3d> gone;
  for (const std::uint32_t c : silenced) gone.emplace_back(&origins_[3 * static_cast<std::size_t>(c)]);
  const auto near_gone = [&](const Eigen::Vector3d& q) {
    for (const Eigen::Vector3d& o : gone)
      if ((q - o).squaredNorm() <= near_sq) return true;
    return false;
  };
  std::size_t next = 0;  // in earlier, whose lattice indices ascend as the walk's do
  const auto append = [&](const double* p, std::uint32_t k) {
    xyz.insert(xyz.end(), p, p + 3);
    if (lattice_index) lattice_index->push_back(k);
  };
  WalkState state;
  Eigen::Vector3d out;
  walk(s, spacing, shift, [&](std::uint32_t k, double u, double v, const Eigen::Vector3d& q) {
    if (!near_gone(q)) {
      while (next < earlier.lattice_index.size() && earlier.lattice_index[next] < k) ++next;
      if (next < earlier.lattice_index.size() && earlier.lattice_index[next] == k) append(&earlier.xyz[3 * next], k);
      return;
    }
    if (consolidate(s, u, v, q, state, out)) append(out.data(), k);
  });
}

double SurfaceSampler::owned_area(std::size_t s, double lattice_step) const {
  std::size_t count = 0;
  WalkState state;
  walk(s, lattice_step, {0, 0}, [&](std::uint32_t, double, double v, const Eigen::Vector3d& q) {
    count += owns(s, q, v, false, state);
  });
  return static_cast<double>(count) * lattice_step * lattice_step;
}

}  // namespace sspc::engine
