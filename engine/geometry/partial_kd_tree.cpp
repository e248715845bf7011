#include "engine/geometry/partial_kd_tree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

// PointKdTree's leaf size (kd_tree.cpp): a node of up to this many points
// is not split.
constexpr std::size_t kLeafPoints = 32;
// nanoflann's tolerance for the axes long enough to split along.
constexpr double kSpanTolerance = 0.00001;

double squared(double v) { return v * v; }

}  // namespace

PartialKdTree::PartialKdTree(std::span<const double> xyz) : xyz_(xyz) {
  const std::size_t n = xyz.size() / 3;
  if (xyz.size() % 3 != 0 || n == 0 || n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, "partial k-d tree: " + std::to_string(xyz.size()) + " coordinates");
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::uint32_t{0});
  for (int a = 0; a < 3; ++a) min_max(0, n, a, root_box_[a].low, root_box_[a].high);
  nodes_.push_back({0, n, root_box_});
}

bool PartialKdTree::is_leaf(const Node& node) const { return node.end - node.begin <= kLeafPoints; }

void PartialKdTree::min_max(std::size_t begin, std::size_t end, int axis, double& low, double& high) const {
  low = high = coordinate(begin, axis);
  for (std::size_t k = begin + 1; k < end; ++k) {
    const double v = coordinate(k, axis);
    if (v < low) low = v;
    if (v > high) high = v;
  }
}

// nanoflann's planeSplit, step for step: the swaps decide which points each
// child holds, and in what order its leaves are read.
void PartialKdTree::partition(std::size_t begin, std::size_t end, int axis, double value, std::size_t& below_end,
                              std::size_t& at_end) {
  const std::size_t count = end - begin;
  const auto at = [&](std::size_t k) { return coordinate(begin + k, axis); };
  std::size_t left = 0, right = count - 1;
  for (;;) {
    while (left <= right && at(left) < value) ++left;
    while (right && left <= right && at(right) >= value) --right;
    if (left > right || !right) break;
    std::swap(order_[begin + left], order_[begin + right]);
    ++left, --right;
  }
  below_end = left;
  right = count - 1;
  for (;;) {
    while (left <= right && at(left) <= value) ++left;
    while (right && left <= right && at(right) > value) --right;
    if (left > right || !right) break;
    std::swap(order_[begin + left], order_[begin + right]);
    ++left, --right;
  }
  at_end = left;
}

// nanoflann's middleSplit_: along the axis of the widest spread among those
// whose box is nearly the longest, at the box's middle held within the
// points, the children as even as the points equal to that value allow.
void PartialKdTree::split(std::uint32_t index) {
  const Node node = nodes_[index];
  const std::size_t count = node.end - node.begin;
  double longest = node.box[0].high - node.box[0].low;
  for (int a = 1; a < 3; ++a) longest = std::max(longest, node.box[a].high - node.box[a].low);
  double widest_spread = -1;
  int axis = 0;
  for (int a = 0; a < 3; ++a) {
    if (!(node.box[a].high - node.box[a].low > (1 - kSpanTolerance) * longest)) continue;
    double low, high;
    min_max(node.begin, node.end, a, low, high);
    if (high - low > widest_spread) axis = a, widest_spread = high - low;
  }
  const double middle = (node.box[axis].low + node.box[axis].high) / 2;
  double low, high;
  min_max(node.begin, node.end, axis, low, high);
  const double value = middle < low ? low : (middle > high ? high : middle);
  std::size_t below_end = 0, at_end = 0;
  partition(node.begin, node.end, axis, value, below_end, at_end);
  const std::size_t half = count / 2;
  const std::size_t cut = node.begin + (below_end > half ? below_end : (at_end < half ? at_end : half));

  Node lower{node.begin, cut, node.box};
  lower.box[axis].high = value;
  Node upper{cut, node.end, node.box};
  upper.box[axis].low = value;
  double unused;
  Node& parent = nodes_[index];
  parent.axis = axis;
  min_max(lower.begin, lower.end, axis, unused, parent.lower_high);
  min_max(upper.begin, upper.end, axis, parent.upper_low, unused);
  parent.lower = static_cast<std::uint32_t>(nodes_.size());
  parent.upper = parent.lower + 1;
  nodes_.push_back(lower);  // `parent` is not read past here
  nodes_.push_back(upper);
}

// nanoflann's searchLevel with a result set of one (KNNResultSet): the
// same sums in the same order, so the same comparisons.
void PartialKdTree::search(std::uint32_t index, const double* query, double bound, std::array<double, 3>& gaps,
                           Best& best) {
  if (is_leaf(nodes_[index])) {
    const Node& leaf = nodes_[index];
    for (std::size_t k = leaf.begin; k < leaf.end; ++k) {
      const double* p = &xyz_[3 * std::size_t{order_[k]}];
      double d = 0;
      for (int a = 0; a < 3; ++a) {
        const double diff = query[a] - p[a];
        d += diff * diff;
      }
      if (d < best.distance) best = {d, order_[k]};  // strictly: the first of equals stays
    }
    return;
  }
  if (nodes_[index].lower == kUnsplit) split(index);
  const Node& node = nodes_[index];
  const int axis = node.axis;
  const double v = query[axis];
  const bool lower_first = (v - node.lower_high) + (v - node.upper_low) < 0;
  const std::uint32_t first = lower_first ? node.lower : node.upper;
  const std::uint32_t second = lower_first ? node.upper : node.lower;
  const double cut_gap = squared(v - (lower_first ? node.upper_low : node.lower_high));
  search(first, query, bound, gaps, best);  // may split nodes: `node` is not read past here
  const double held = gaps[axis];
  bound = bound + cut_gap - held;
  gaps[axis] = cut_gap;
  if (bound <= best.distance) search(second, query, bound, gaps, best);
  gaps[axis] = held;
}

std::uint32_t PartialKdTree::nearest(const double* query) {
  // nanoflann's computeInitialDistances: the gaps to the cloud's box.
  std::array<double, 3> gaps = {0, 0, 0};
  double bound = 0;
  for (int a = 0; a < 3; ++a) {
    if (query[a] < root_box_[a].low) gaps[a] = squared(query[a] - root_box_[a].low), bound += gaps[a];
    if (query[a] > root_box_[a].high) gaps[a] = squared(query[a] - root_box_[a].high), bound += gaps[a];
  }
  Best best{std::numeric_limits<double>::max(), 0};
  search(0, query, bound, gaps, best);
  return best.index;
}

}  // namespace sspc::engine
