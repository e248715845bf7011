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

// Weighted least squares h ~ quadric(u/R, v/R) over the points with keep[i].
Quadric fit_quadric(std::span<const Eigen::Vector3d> local,
                    const std::vector<double>& weight,
                    const std::vector<char>& keep, double inv_r) {
  // The normal matrix is symmetric: only its lower triangle is summed, each
  // term (w m_r) m_c as the full outer product sums it, and mirrored once at
  // the end, so the fit is the same to the bit at 21 of 36 products a point.
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Quadric b = Quadric::Zero();
  int count = 0;
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (!keep[i]) continue;
    const Quadric m = monomials(local[i].x() * inv_r, local[i].y() * inv_r);
    const double w = weight[i], wz = weight[i] * local[i].z();
    for (int r = 0; r < 6; ++r) {
      const double wm = w * m[r];
      for (int c = 0; c <= r; ++c) a(r, c) += wm * m[c];
      b[r] += wz * m[r];
    }
    ++count;
  }
  Quadric c = Quadric::Zero();
  if (count == 0) return c;
  for (int r = 0; r < 6; ++r)
    for (int c = r + 1; c < 6; ++c) a(r, c) = a(c, r);
  // Too few points for curvature: fit a plane, or a constant.
  const int terms = count >= 12 ? 6 : (count >= 4 ? 3 : 1);
  a.diagonal().array() += 1e-9 * (a.trace() + 1e-30);
  c.head(terms) = a.topLeftCorner(terms, terms).ldlt().solve(b.head(terms));
  return c;
}

double evaluate(const Quadric& c, double u, double v) {
  return c.dot(monomials(u, v));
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
  Quadric quad = fit_quadric(local, weight, keep, inv_r);
  // Signed, off the quadric in use, while residuals_current.
  std::vector<double>& residual = scratch.residual;
  residual.resize(n);
  bool residuals_current = false;
  if (n >= 8) {
    for (std::size_t i = 0; i < n; ++i)
      residual[i] = local[i].z() - evaluate(quad, local[i].x() * inv_r, local[i].y() * inv_r);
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
        quad = fit_quadric(local, weight, keep, inv_r);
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
    const double res = residuals_current ? residual[i] : local[i].z() - evaluate(quad, u * inv_r, v * inv_r);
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
