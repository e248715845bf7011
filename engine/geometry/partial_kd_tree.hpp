#pragma once
// The nearest point as PointKdTree::knn_search(query, 1) finds it, for a
// few queries, with the tree built only where those queries go.
//
// The attribute transfer asks a tree only about the queries its grid cannot
// settle (two points equally near, or none within the grid's reach: about
// ten of 110,000 on autzen), and where points tie, the tree's choice among
// them fixes the bytes. Building the whole tree for so few costs more than
// all their searches: every level of it reads every point three or four
// times. This tree makes the same nodes as PointKdTree's (nanoflann's
// KDTreeSingleIndexAdaptor, leaves of up to 32 points, the middle split of
// its bounding box) but splits a node only when a search enters it, and
// searches as that tree does, with the same arithmetic, so it returns the
// same point:
//  - a node's split reads and permutes only the points of its own range,
//    so a node split late holds the points, in the order, that the whole
//    build gives it;
//  - a split depends on the node's points and on the box its parent passes
//    down (the parent's box cut at the parent's split value), which this
//    tree keeps per node; the bounds a search reads at a node (the largest
//    coordinate of the lower child along the split axis, the smallest of
//    the upper) are those children's points' own, which the whole build
//    gathers from below and this tree reads off the points at the split;
//  - the search visits the children in the same order (the nearer side of
//    the split first), prunes with the same incremental bound, and keeps
//    a point only when strictly nearer than the best so far, so of equally
//    near points the first visited wins in both.
// tests/geometry/partial_kd_tree_test.cpp checks every answer against
// PointKdTree on clouds full of ties.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sspc::engine {

class PartialKdTree {
 public:
  // xyz: 3*N finite doubles (0 < N < 2^32), read in place: they must
  // outlive the tree.
  explicit PartialKdTree(std::span<const double> xyz);

  // The index of the point nearest `query` (of equals, the one
  // PointKdTree::knn_search(query, 1) gives). Splits the nodes the search
  // enters for the first time, so not const, and not for several threads.
  std::uint32_t nearest(const double* query);

 private:
  struct Bound {
    double low, high;
  };
  using Box = std::array<Bound, 3>;
  static constexpr std::uint32_t kUnsplit = 0;  // no node has the root as a child
  struct Node {
    std::size_t begin, end;  // the node's points: order_[begin, end)
    Box box;                 // as the parent passes it down
    std::uint32_t lower = kUnsplit, upper = kUnsplit;  // children, once split
    int axis = 0;
    double lower_high = 0, upper_low = 0;  // the children's extents along axis
  };
  struct Best {
    double distance;
    std::uint32_t index;
  };

  double coordinate(std::size_t slot, int axis) const { return xyz_[3 * std::size_t{order_[slot]} + axis]; }
  bool is_leaf(const Node& node) const;
  void split(std::uint32_t node);
  void min_max(std::size_t begin, std::size_t end, int axis, double& low, double& high) const;
  // Points [begin, end) reordered below, at and above `value` along `axis`;
  // below ends at `below_end`, at ends at `at_end` (relative to begin).
  void partition(std::size_t begin, std::size_t end, int axis, double value, std::size_t& below_end,
                 std::size_t& at_end);
  void search(std::uint32_t node, const double* query, double bound, std::array<double, 3>& gaps, Best& best);

  std::span<const double> xyz_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
  Box root_box_;
};

}  // namespace sspc::engine
