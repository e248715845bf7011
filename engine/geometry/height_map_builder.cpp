#include "engine/geometry/height_map_builder.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace sspc::engine {

namespace {

using Quadric = Eigen::Matrix<double, 6, 1>;

// Resolution of the residual detail, in cells per radius.
constexpr int kLatticeCellsPerRadius = 8;

Quadric monomials(double u, double v) {
  Quadric m;
  m << 1, u, v, u * u, u * v, v * v;
  return m;
}

using Pair = Eigen::Vector2d;

// Two monomials of a point, m[2k] and m[2k + 1], as one pair.
Pair pair_of(const Quadric& m, int k) { return m.segment<2>(2 * k); }

// The sums of the normal equations over the points with keep[i], in two
// sweeps whose sums fit the registers: rows 0 to 3 and the right-hand side,
// then rows 4 and 5. Row r's lower triangle is summed two columns a pair,
// pairs 0 .. r / 2 (the odd column of its last pair past the triangle,
// unused); every sum takes its terms (w m_r) m_c in the points' order, as
// a sum of scalars one at a time does (the pair's lanes are two scalars).
struct NormalSums {
  Pair row[6][3];
  Pair rhs[3];
};

NormalSums normal_sums(std::span<const Eigen::Vector3d> local, std::span<const Quadric> monomial,
                       const std::vector<double>& weight, const std::vector<char>& keep) {
  NormalSums s;
  for (auto& row : s.row)
    for (Pair& p : row) p.setZero();
  for (Pair& p : s.rhs) p.setZero();
  Pair r0 = Pair::Zero(), r1 = Pair::Zero(), r20 = Pair::Zero(), r21 = Pair::Zero(), r30 = Pair::Zero(),
       r31 = Pair::Zero(), b0 = Pair::Zero(), b1 = Pair::Zero(), b2 = Pair::Zero();
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (!keep[i]) continue;
    const Quadric& m = monomial[i];
    const double w = weight[i], wz = weight[i] * local[i].z();
    const Pair m01 = pair_of(m, 0), m23 = pair_of(m, 1), m45 = pair_of(m, 2);
    r0 += (w * m[0]) * m01;
    r1 += (w * m[1]) * m01;
    r20 += (w * m[2]) * m01;
    r21 += (w * m[2]) * m23;
    r30 += (w * m[3]) * m01;
    r31 += (w * m[3]) * m23;
    b0 += wz * m01;
    b1 += wz * m23;
    b2 += wz * m45;
  }
  Pair r40 = Pair::Zero(), r41 = Pair::Zero(), r42 = Pair::Zero(), r50 = Pair::Zero(), r51 = Pair::Zero(),
       r52 = Pair::Zero();
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (!keep[i]) continue;
    const Quadric& m = monomial[i];
    const double w = weight[i];
    const Pair m01 = pair_of(m, 0), m23 = pair_of(m, 1), m45 = pair_of(m, 2);
    r40 += (w * m[4]) * m01;
    r41 += (w * m[4]) * m23;
    r42 += (w * m[4]) * m45;
    r50 += (w * m[5]) * m01;
    r51 += (w * m[5]) * m23;
    r52 += (w * m[5]) * m45;
  }
  s.row[0][0] = r0;
  s.row[1][0] = r1;
  s.row[2][0] = r20;
  s.row[2][1] = r21;
  s.row[3][0] = r30;
  s.row[3][1] = r31;
  s.row[4][0] = r40;
  s.row[4][1] = r41;
  s.row[4][2] = r42;
  s.row[5][0] = r50;
  s.row[5][1] = r51;
  s.row[5][2] = r52;
  s.rhs[0] = b0;
  s.rhs[1] = b1;
  s.rhs[2] = b2;
  return s;
}

// Weighted least squares h ~ quadric(u/R, v/R) over the points with keep[i]
// (monomial[i]: point i's at (u, v) / R).
Quadric fit_quadric(std::span<const Eigen::Vector3d> local, std::span<const Quadric> monomial,
                    const std::vector<double>& weight, const std::vector<char>& keep) {
  // The normal matrix is symmetric: only its lower triangle is summed, each
  // term (w m_r) m_c as the full outer product sums it, and mirrored once at
  // the end, so the fit is the same to the bit at 21 of 36 products a point.
  const NormalSums sums = normal_sums(local, monomial, weight, keep);
  const auto count = std::count(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(local.size()), 1);
  Quadric c = Quadric::Zero();
  if (count == 0) return c;
  Eigen::Matrix<double, 6, 6> a;
  Quadric b;
  for (int r = 0; r < 6; ++r) {
    for (int col = 0; col <= r; ++col) a(r, col) = a(col, r) = sums.row[r][col / 2][col % 2];
    b[r] = sums.rhs[r / 2][r % 2];
  }
  // Too few points for curvature: fit a plane, or a constant.
  const int terms = count >= 12 ? 6 : (count >= 4 ? 3 : 1);
  a.diagonal().array() += 1e-9 * (a.trace() + 1e-30);
  c.head(terms) = a.topLeftCorner(terms, terms).ldlt().solve(b.head(terms));
  return c;
}

// Whether no |residual| exceeds max(8 m, least_limit), m the median (the
// n/2-th smallest, 0-based), decided without finding m where it can be: a
// largest |residual| x within least_limit keeps all, and so does one with
// no more than n/2 of them below x/8 (then m >= x/8). False when unsure
// (a NaN among them, or x/8 not exact).
bool keeps_all(const std::vector<double>& residual, double least_limit) {
  double largest = 0;
  bool nan = false;
  for (const double e : residual) {
    largest = std::max(largest, std::abs(e));
    nan = nan || std::isnan(e);
  }
  if (nan) return false;
  if (largest <= least_limit) return true;
  const double eighth = largest * 0.125;
  if (eighth * 8 != largest) return false;
  std::size_t below = 0;
  for (const double e : residual) below += std::abs(e) < eighth;
  return below <= residual.size() / 2;
}

// Nodes of the residual lattice per side.
constexpr int kLatticeNodes = kLatticeCellsPerRadius * 2 + 1;

}  // namespace

HeightMapBuilder::HeightMapBuilder(const RadialGrid& grid) : grid_(grid) {
  const int b = grid_.bins();
  const double r = grid_.radius();
  const double inv_r = 1.0 / r;
  const int g = kLatticeNodes;
  const double step = r / kLatticeCellsPerRadius;
  samples_.resize(static_cast<std::size_t>(b) * b);
  for (int k = 0; k < b * b; ++k) {
    const double u = grid_.sample_u(k), v = grid_.sample_v(k);
    const double x = (u + r) / step, y = (v + r) / step;
    const int x0 = std::clamp(static_cast<int>(x), 0, g - 2);
    const int y0 = std::clamp(static_cast<int>(y), 0, g - 2);
    const double fx = x - x0, fy = y - y0;
    SampleTerms& t = samples_[k];
    t.monomials = monomials(u * inv_r, v * inv_r);
    t.corner = y0 * g + x0;
    t.tent = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  }
}

void HeightMapBuilder::build(std::span<const Eigen::Vector3d> local, PatchSamples& out) const {
  Scratch scratch;
  build(local, out, scratch);
}

void HeightMapBuilder::build(std::span<const Eigen::Vector3d> local, PatchSamples& out, Scratch& scratch) const {
  const double r = grid_.radius();
  const double inv_r = 1.0 / r;
  const std::size_t n = local.size();
  std::vector<double>& weight = scratch.weight;
  weight.resize(n);
  std::vector<char>& keep = scratch.keep;
  keep.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double rho2 = (local[i].x() * local[i].x() + local[i].y() * local[i].y()) * inv_r * inv_r;
    weight[i] = std::max(0.05, 1 - rho2);  // the seed's own sheet dominates
  }
  // Each point's monomials, once, for the fits and the quadric's value
  // there (the residuals): loading as pairs monomials just stored one by
  // one would wait for the stores at each point.
  std::vector<Quadric>& monomial = scratch.monomials;
  monomial.resize(n);
  for (std::size_t i = 0; i < n; ++i) monomial[i] = monomials(local[i].x() * inv_r, local[i].y() * inv_r);
  Quadric quad = fit_quadric(local, monomial, weight, keep);
  // Signed, off the quadric in use, while residuals_current.
  std::vector<double>& residual = scratch.residual;
  residual.resize(n);
  bool residuals_current = false;
  if (n >= 8) {
    for (std::size_t i = 0; i < n; ++i) residual[i] = local[i].z() - quad.dot(monomial[i]);
    // Points off the quadric by more than 8 median residuals (and 1e-3 R)
    // are outliers. With every point kept the fit would sum the same terms
    // again and come out the same: most patches of a clean surface keep all.
    if (keeps_all(residual, 1e-3 * r)) {
      residuals_current = true;
    } else {
      std::vector<double>& sorted = scratch.sorted;
      sorted.resize(n);
      for (std::size_t i = 0; i < n; ++i) sorted[i] = std::abs(residual[i]);
      auto mid = sorted.begin() + sorted.size() / 2;
      std::nth_element(sorted.begin(), mid, sorted.end());
      const double limit = std::max(8.0 * *mid, 1e-3 * r);
      bool rejected_any = false;
      for (std::size_t i = 0; i < n; ++i) {
        keep[i] = std::abs(residual[i]) <= limit;
        rejected_any = rejected_any || !keep[i];
      }
      if (rejected_any)
        quad = fit_quadric(local, monomial, weight, keep);
      else
        residuals_current = true;
    }
  }

  // Residual detail on a (b+1) x (b+1) lattice over [-R, R]^2, tent splat.
  const int g = kLatticeNodes;
  const double step = r / kLatticeCellsPerRadius;
  std::vector<double>& sum = scratch.sum;
  sum.assign(static_cast<std::size_t>(g) * g, 0.0);
  std::vector<double>& mass = scratch.mass;
  mass.assign(sum.size(), 0.0);
  int inliers = 0;
  std::array<double, PatchSupport::kSectors> reach{};
  double least_reach = 0;  // of reach
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    ++inliers;
    const double u = local[i].x(), v = local[i].y();
    // A point no farther out than every sector's reach so far moves none of
    // them, whatever its sector: its angle is not needed (most points, once
    // the rim has been seen all round).
    const double rho = std::sqrt(u * u + v * v);
    if (rho > least_reach) {
      const int sector = PatchSupport::sector_of(u, v);
      // The least reach moves only when this sector held it.
      const bool held_least = reach[sector] == least_reach;
      reach[sector] = std::max(reach[sector], rho);
      if (held_least) least_reach = *std::min_element(reach.begin(), reach.end());
    }
    const double res = residuals_current ? residual[i] : local[i].z() - quad.dot(monomial[i]);
    const double x = (u + r) / step, y = (v + r) / step;
    const int x0 = std::clamp(static_cast<int>(x), 0, g - 2);
    const int y0 = std::clamp(static_cast<int>(y), 0, g - 2);
    const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
    const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    const int idx[4] = {y0 * g + x0, y0 * g + x0 + 1, (y0 + 1) * g + x0, (y0 + 1) * g + x0 + 1};
    for (int k = 0; k < 4; ++k) {
      sum[idx[k]] += w[k] * res;
      mass[idx[k]] += w[k];
    }
  }
  // Shrink sparse nodes toward the quadric instead of trusting one point.
  constexpr double kPrior = 0.05;
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] /= (mass[k] + kPrior);

  out.heights.resize(samples_.size());
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const SampleTerms& t = samples_[k];
    const int c = t.corner;
    const double detail =
        t.tent[0] * sum[c] + t.tent[1] * sum[c + 1] + t.tent[2] * sum[c + g] + t.tent[3] * sum[c + g + 1];
    out.heights[k] = static_cast<float>(quad.dot(t.monomials) + detail);
  }
  for (int s = 0; s < PatchSupport::kSectors; ++s) {
    const int level = static_cast<int>(std::ceil(reach[s] / r * PatchSupport::kLevels));
    out.support.extent[s] = static_cast<std::uint8_t>(std::clamp(level, 0, PatchSupport::kLevels));
  }
  out.inliers = inliers;
}

}  // namespace sspc::engine
