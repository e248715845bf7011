#pragma once
// Decompression geometry (paper §5): turns decoded patches into points.
// Each patch emits samples of a square lattice in its tangent plane, but only
// where it is the nearest seed among the patches whose surface passes there
// (so overlaps are not doubled), and every emitted point is moved to the
// weighted mean of the positions predicted by all patches covering it, with
// weights falling to zero at each patch's rim (so overlaps are not seamed).
// The encoder runs the same predicate to measure each patch's owned area.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/geometry/height_bounds.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/patch_support.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

struct DecodedPatch {
  LocalFrame frame;
  std::vector<float> heights;  // grid.samples() unweighted heights
  PatchSupport support;
  // A patch without points (too few inliers, or refused by the encoder)
  // neither emits nor competes for its neighbours' points.
  bool emits = true;
};

class SurfaceSampler {
 public:
  // patches must outlive the sampler. sheet_tolerance: how far (along a
  // patch's normal) a point may be from that patch's surface and still count
  // as on it; points farther away belong to another sheet (a thin part's
  // other side) and that patch neither competes for them nor blends them.
  SurfaceSampler(std::span<const DecodedPatch> patches, const RadialGrid& grid,
                 double sheet_tolerance);
  // A sampler over the patches `earlier` was made over, with the same
  // seeds, frames, heights and supports, of which some may have stopped
  // emitting (or started) since: the seeds' neighbourhoods, the height
  // bounds and the lattices are earlier's, not found again.
  SurfaceSampler(const SurfaceSampler& earlier, std::span<const DecodedPatch> patches);

  std::size_t patch_count() const { return patches_.size(); }
  // The patches whose surface may reach patch s's points: those that emit
  // and whose seeds lie within 2R of its seed.
  std::span<const std::uint32_t> competitors(std::size_t s) const {
    return std::span<const std::uint32_t>(candidates_).subspan(
        candidate_offsets_[s], candidate_offsets_[s + 1] - candidate_offsets_[s]);
  }

  // Precomputes the lattice of this spacing and shift, if it is not too
  // fine (before sampling starts; not thread-safe): patches sampled at it
  // skip the polar coordinates and interpolation weights of every lattice
  // point.
  void add_lattice(double spacing, const std::array<double, 2>& shift = {0, 0});
  // Appends to xyz the consolidated points owned by patch s on a lattice of
  // the given spacing, through the seed or, with a shift, through the seed
  // moved by shift · spacing along (t1, t2) (shift in [0, 1)²). With
  // lattice_index, appends there the lattice point each came from.
  void sample(std::size_t s, double spacing, std::vector<double>& xyz,
              const std::array<double, 2>& shift = {0, 0},
              std::vector<std::uint32_t>* lattice_index = nullptr) const;
  // Patch s's points of an earlier sample (in lattice order, a subset of
  // what it emitted, each with its lattice point), for resample().
  struct EarlierPoints {
    std::span<const double> xyz;
    std::span<const std::uint32_t> lattice_index;
  };
  // What sample() gives on this sampler, when `earlier` came from one over
  // the same patches (this one's lattices, frames and heights) where the
  // patches `silenced`, since taken out, still competed with s: only the
  // lattice points within R of one of them are sampled again, the others
  // keep their earlier points (surface_sampler.cpp says why that is exact).
  // Points the caller dropped from `earlier` stay dropped.
  void resample(std::size_t s, double spacing, const std::array<double, 2>& shift,
                std::span<const std::uint32_t> silenced, const EarlierPoints& earlier,
                std::vector<double>& xyz, std::vector<std::uint32_t>* lattice_index = nullptr) const;
  // Area of the tangent-plane region patch s owns, counted on a lattice.
  double owned_area(std::size_t s, double lattice_step) const;

 private:
  struct LatticePoint {
    double u, v, rho, phi;
    RadialGrid::Stencil stencil;
  };
  struct Lattice {
    double spacing;
    std::array<double, 2> shift;
    std::vector<LatticePoint> points;
  };
  Lattice make_lattice(double spacing, const std::array<double, 2>& shift = {0, 0}) const;
  struct Projection {
    Eigen::Vector3d position;  // predicted surface point
    double weight;
  };
  // Walks the lattice of patch s; for each of its lattice points on the
  // patch's support calls emit(lattice index, u, v, surface point).
  template <class Emit>
  void walk(std::size_t s, double spacing, const std::array<double, 2>& shift, Emit&& emit) const;
  // What one walk over a patch's lattice carries from point to point: the
  // blend's scratch, and the competitor (its position among s's) that took
  // the last point away from s, which the next point, a lattice step off,
  // mostly loses to as well.
  static constexpr std::uint32_t kNoCompetitor = ~std::uint32_t{0};
  struct WalkState {
    std::vector<Projection> blend;
    std::uint32_t last_owner = kNoCompetitor;
    std::vector<std::uint32_t> closer, farther;  // s's competitors within R of q, by their seeds
    // The competitors (their positions among s's) whose seeds may lie
    // within R of a point of the lattice row at tangent coordinate row_v.
    std::vector<std::uint32_t> row;
    double row_v = 0;
    bool row_known = false;
  };
  // Sets state.row for the row of patch s's lattice at v.
  void competitors_near_row(std::size_t s, double v, WalkState& state) const;
  // The consolidated point of patch s at its surface point q (tangent
  // coordinates u, v), when s owns q.
  bool consolidate(std::size_t s, double u, double v, const Eigen::Vector3d& q, WalkState& state,
                   Eigen::Vector3d& out) const;
  // Whether s owns q, the surface point of its lattice row at v; with_blend,
  // state.blend holds the projections of the farther competitors too.
  // state.last_owner: where to look first, updated.
  bool owns(std::size_t s, const Eigen::Vector3d& q, double v, bool with_blend, WalkState& state) const;
  // q in patch c's frame: its offset from the seed, tangent coordinates
  // and their radius, as project() computes them.
  struct InFrame {
    Eigen::Vector3d d;
    double u, v, rho;
  };
  InFrame in_frame(std::size_t c, const Eigen::Vector3d& q) const;
  // at: of a q within R of patch c's seed (the caller has checked).
  bool project(std::size_t c, const InFrame& at, Projection& out) const;
  // What project() answers, told by patch c's height bounds and support
  // reach where they decide it by a margin, and by project() elsewhere: an
  // ownership test needs only the answer.
  bool lands_on(std::size_t c, const Eigen::Vector3d& q) const;
  enum class Verdict : unsigned char { Off, On, Unsure };
  Verdict verdict(std::size_t c, const InFrame& at) const;
  // Whether a height within `range` lies within the sheet tolerance of
  // `offset`: On when all of it surely does, Off when none.
  Verdict height_verdict(const HeightBounds::Range& range, double offset) const;
  // Where patch c's support surely holds a point (rho <= inner) and
  // surely does not (rho > outer), whatever its angle.
  struct SupportReach {
    double inner, outer;
  };
  static SupportReach support_reach(const PatchSupport& support, double radius);

  std::span<const DecodedPatch> patches_;
  const RadialGrid& grid_;
  double radius_;
  double tolerance_;
  std::vector<Lattice> lattices_;
  std::vector<double> origins_;
  // Height bounds and support reach of each emitting patch not yet bounded.
  void bound_emitting();
  // The competitors: of the patches within 2R, those that emit.
  void choose_candidates();

  std::vector<std::uint32_t> near_offsets_;       // CSR over near_
  std::vector<std::uint32_t> near_;               // every patch within 2R, by index
  std::vector<std::uint32_t> candidate_offsets_;  // CSR over candidates_
  std::vector<std::uint32_t> candidates_;         // those of them that emit
  std::vector<double> candidate_origins_;         // their seeds, 3 per candidate
  HeightBounds bounds_;
  // Per patch, together (one read of memory for a verdict): its support
  // reach as a range (inner, outer), then its grid_.band_count() bands.
  std::size_t bounds_stride() const { return static_cast<std::size_t>(grid_.band_count()) + 1; }
  std::vector<HeightBounds::Range> bands_;
  std::vector<std::uint8_t> bounded_;  // per patch: its bands and reach are set
};

}  // namespace sspc::engine
