#include "engine/geometry/kd_tree.hpp"

#include <cmath>
#include <limits>

namespace sspc::engine {

namespace {

// nanoflann keeps a point only when its distance is strictly below
// worstDist(); reporting the next double up makes the radius inclusive, as
// the cover property of the seeds (||p - s|| <= R) needs.
struct InclusiveRadius {
  double radius_sq;
  bool full() const { return true; }
  double worstDist() const {
    return std::nextafter(radius_sq, std::numeric_limits<double>::infinity());
  }
};

// Counts without storing: the neighbourhood sizes used for outlier rejection
// and density estimation need no indices.
struct CountingResultSet : InclusiveRadius {
  std::size_t count = 0;
  bool addPoint(double dist, std::uint32_t) {
    if (dist <= radius_sq) ++count;
    return true;
  }
  std::size_t size() const { return count; }
};

// Stops at the first point within the radius.
struct AnyResultSet : InclusiveRadius {
  bool found = false;
  bool addPoint(double dist, std::uint32_t) {
    found = dist <= radius_sq;
    return !found;
  }
  std::size_t size() const { return found ? 1 : 0; }
};

struct CollectingResultSet : InclusiveRadius {
  std::vector<std::pair<std::uint32_t, double>>* out;
  bool addPoint(double dist, std::uint32_t index) {
    if (dist <= radius_sq) out->emplace_back(index, dist);
    return true;
  }
  std::size_t size() const { return out->size(); }
};

// The nearest so far, of equals the smallest index. nanoflann offers a
// point only when it is strictly nearer than worstDist() and enters a branch
// only when its bound is at most that: a little past the best keeps every
// equal point on offer, however the bounds' sums round.
struct NearestResultSet {
  double radius_sq;
  std::optional<std::pair<std::uint32_t, double>> best;
  bool full() const { return true; }
  double worstDist() const {
    const double d = best ? best->second : radius_sq;
    return std::nextafter(d * (1 + 1e-9), std::numeric_limits<double>::infinity());
  }
  bool addPoint(double dist, std::uint32_t index) {
    if (dist <= radius_sq && (!best || dist < best->second || (dist == best->second && index < best->first)))
      best = std::pair{index, dist};
    return true;
  }
  std::size_t size() const { return best ? 1 : 0; }
};

}  // namespace

PointKdTree::PointKdTree(std::span<const double> xyz) : xyz_(xyz) {
  index_ = std::make_unique<Index>(3, *this,
                                   nanoflann::KDTreeSingleIndexAdaptorParams(32));
  if (size() > 0) index_->buildIndex();
}

void PointKdTree::radius_search(
    const double* query, double radius,
    std::vector<std::pair<std::uint32_t, double>>& out) const {
  out.clear();
  if (size() == 0) return;
  CollectingResultSet results{{radius * radius}, &out};
  index_->findNeighbors(results, query, nanoflann::SearchParams(32, 0, false));
}

std::size_t PointKdTree::count_within(const double* query, double radius) const {
  if (size() == 0) return 0;
  CountingResultSet results{{radius * radius}};
  index_->findNeighbors(results, query, nanoflann::SearchParams(32, 0, false));
  return results.count;
}

bool PointKdTree::any_within(const double* query, double radius) const {
  if (size() == 0) return false;
  AnyResultSet results{{radius * radius}};
  index_->findNeighbors(results, query, nanoflann::SearchParams(32, 0, false));
  return results.found;
}

std::optional<std::pair<std::uint32_t, double>> PointKdTree::nearest_within(const double* query,
                                                                            double radius) const {
  if (size() == 0 || !(radius >= 0)) return std::nullopt;
  NearestResultSet results{radius * radius, std::nullopt};
  index_->findNeighbors(results, query, nanoflann::SearchParams(32, 0, false));
  return results.best;
}

std::size_t PointKdTree::knn_search(const double* query, std::size_t k,
                                    std::uint32_t* indices,
                                    double* squared_distances) const {
  if (size() == 0 || k == 0) return 0;
  nanoflann::KNNResultSet<double, std::uint32_t> results(k);
  results.init(indices, squared_distances);
  index_->findNeighbors(results, query, nanoflann::SearchParams());
  return results.size();
}

}  // namespace sspc::engine
