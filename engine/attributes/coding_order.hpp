#pragma once
// The order in which a tile's attribute values are coded, and for each
// point the earlier points that predict it. Built from the decoded
// positions alone, so the encoder and the decoder build the same one.
//
// The points are put on a lattice of 2^21 cells along the largest side of
// their bounding box and sorted by the Morton code of their cell (equal
// codes by point index). Each point, in that order, takes as predictors up
// to kMaxNeighbours of the kWindow points before it: the nearest by squared
// lattice distance (an exact integer), equal ones the most recent first.
// The lattice, the sort and the search use only exact integer arithmetic
// after the one rounding of each coordinate (the search holds its integers,
// all under 2^53, in doubles to vectorise), so the result does not depend on
// the machine, the compiler's float contraction or any thread count. A window
// rather than a full search keeps the build linear (as G-PCC's predicting
// transform does): a million points in random order take about 0.3 s of one
// core.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

#include "engine/piece_runner.hpp"

namespace sspc::engine {

// 4 bytes: a tile's every stream reads each point's predictors again, and
// its distance lives on only in the weights.
struct Predictor {
  std::uint32_t position = 0;  // in coding order, before the predicted point's
};

// What the weighted prediction of the continuous schemes
// (attribute_coder.hpp) needs of a point's predictors, the same doubles for
// every attribute of a tile, so its order computes them once: the weights
// 1 / max(1, squared lattice distance) of the second and third predictors
// (0 past the count; the nearest one's offset from itself is 0, so its
// weight never multiplies one), the sum of all the weights, added nearest
// first, and 1 over that sum (0 for a point without predictors).
struct PredictorWeights {
  double inverse_distance[2] = {0, 0};
  double total = 0;
  double inverse_total = 0;
};

// The weight of a predictor at `squared_distance` lattice cells squared.
inline double predictor_weight(std::uint64_t squared_distance) {
  return 1.0 / static_cast<double>(std::max<std::uint64_t>(squared_distance, 1));
}

class CodingOrder {
 public:
  static constexpr int kLatticeBits = 21;
  static constexpr std::size_t kMaxNeighbours = 3;
  static constexpr std::size_t kWindow = 128;
  static_assert(kMaxNeighbours == 1 + std::size(PredictorWeights{}.inverse_distance));

  // xyz: 3*N doubles (N < 2^32), the decoded points in decoder order; not
  // kept. Non-finite coordinates go to lattice cell 0 (still deterministic).
  // `run` takes the predictor search in pieces of fixed points (the result
  // does not depend on how they run).
  explicit CodingOrder(std::span<const double> xyz, const PieceRunner& run = {});

  // Points coded in their own order, each predicted by the (up to) 3 before
  // it at squared distances 1, 4 and 9: for points that come in the order a
  // scanner took them (kept points in input order), whose neighbours in
  // time carry the attributes a spatial order scatters (GPS time above all).
  static CodingOrder in_sequence(std::size_t n);

  std::size_t size() const { return order_.size(); }
  // The point coded at `position` (an index into the decoded points).
  std::uint32_t point(std::size_t position) const { return order_[position]; }
  std::span<const std::uint32_t> points() const { return order_; }
  // The predictors of the point at `position`, nearest first (0 to 3; none
  // for position 0).
  std::span<const Predictor> predictors(std::size_t position) const {
    return {&predictors_[kMaxNeighbours * position], predictor_count_[position]};
  }
  const PredictorWeights& weights(std::size_t position) const { return weights_[position]; }

 private:
  CodingOrder() = default;

  std::vector<std::uint32_t> order_;
  std::vector<std::uint8_t> predictor_count_;
  std::vector<Predictor> predictors_;  // kMaxNeighbours per position
  std::vector<PredictorWeights> weights_;
};

}  // namespace sspc::engine
