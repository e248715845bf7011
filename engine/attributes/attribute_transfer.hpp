#pragma once
// Attribute values moved from a tile's input points onto its decoded points.
// The decoder resamples the surface, so its points are not the input's:
// every decoded point needs a value the input defines near it. Both ways of
// pairing the clouds are kept, as MPEG's attribute metric (and G-PCC's
// recolouring) does: each decoded point's nearest input point ("forward")
// and each input point's nearest decoded point ("backward"). The attribute
// error of a decoded cloud is the larger of the two mean square errors,
//   forward:  mean over decoded j of (c_j - v_{nearest input of j})^2,
//   backward: mean over input i of (v_i - c_{nearest decoded of i})^2,
// which is what continuous() minimises and measure() reports.
//
// decoded_xyz: 3*D doubles, input_xyz: 3*N doubles (own points then halo,
// or any order); values are per input point, in that order. Built once per
// tile; the queries run on a grid, and where the grid cannot tell on a k-d
// tree split only where those searches go (engine/geometry/nearest_point_grid.hpp,
// partial_kd_tree.hpp). Neither cloud needs to
// outlive the transfer.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/piece_runner.hpp"

namespace sspc::engine {

// Both directions of the attribute error of D decoded values against N
// input values (see the top of this file).
struct TransferError {
  double forward_mse = 0;   // over decoded points
  double backward_mse = 0;  // over input points
  // Shares of points whose value equals that of their nearest point in the
  // other cloud, in [0, 1]: the measure for categorical attributes.
  double forward_agreement = 1;
  double backward_agreement = 1;

  double mse() const { return forward_mse > backward_mse ? forward_mse : backward_mse; }
  double agreement() const {
    return forward_agreement < backward_agreement ? forward_agreement : backward_agreement;
  }
  // 10 log10(peak^2 / mse()); infinity when mse() is 0.
  double psnr(double peak) const;
};

class AttributeTransfer {
 public:
  // InvalidArgument when the decoded cloud has points and the input none,
  // or when a span's length is not a multiple of 3.
  // `run` takes the nearest-neighbour queries in pieces of fixed size (the
  // result does not depend on how they run).
  AttributeTransfer(std::span<const double> decoded_xyz, std::span<const double> input_xyz,
                    const PieceRunner& run = {});

  std::size_t decoded_count() const { return nearest_input_.size(); }
  std::size_t input_count() const { return input_count_; }
  // Per decoded point, the index of its nearest input point (D entries).
  std::span<const std::uint32_t> nearest_input() const { return nearest_input_; }
  // Per input point, the index of its nearest decoded point (N entries;
  // empty when there are no decoded points).
  std::span<const std::uint32_t> nearest_decoded() const { return nearest_decoded_; }

  // Each decoded point takes the value of its nearest input point: never an
  // average, never a value the input does not hold there. input_values: N
  // entries (InvalidArgument otherwise). Returns D values.
  std::vector<double> categorical(std::span<const double> input_values) const;

  // categorical(), except at decoded points where the input points whose
  // nearest decoded point this is (B_j) mostly hold another value: there
  // the value most of B_j hold, where it raises the smaller of the two
  // agreements (measure()). Each switch costs one forward match and gains
  // the backward matches of the difference in votes; switches go by gain,
  // largest first (equal gains by decoded index), while the smaller
  // agreement grows. Still only values of input points near the decoded
  // point, never a blend. Returns D values.
  std::vector<double> categorical_balanced(std::span<const double> input_values) const;

  // Each decoded point j takes a blend of its nearest input's value a_j and
  // of the values of the input points whose nearest decoded point it is
  // (the set B_j):
  //   c_j = ((1 - t) a_j / D + t sum_{B_j} v_i / N) / ((1 - t) / D + t |B_j| / N),
  // the minimiser of (1 - t) forward + t backward error for each j. t = 0 is
  // nearest-neighbour transfer; t is chosen per call among a fixed set and
  // refined, for the smallest larger-of-both error, so the result is never
  // worse than t = 0 by that measure. Returns D values.
  std::vector<double> continuous(std::span<const double> input_values) const;

  // The error of decoded_values (D) against input_values (N).
  TransferError measure(std::span<const double> decoded_values,
                        std::span<const double> input_values) const;

 private:
  void check_input_values(std::span<const double> input_values) const;
  // |B_j|
  std::uint32_t backward_size(std::size_t j) const { return backward_start_[j + 1] - backward_start_[j]; }

  std::size_t input_count_ = 0;                 // N
  std::vector<std::uint32_t> nearest_input_;    // D
  std::vector<std::uint32_t> nearest_decoded_;  // N
  // The input points of each B_j, j after j: those of j start at
  // backward_start_[j] (D + 1 entries).
  std::vector<std::uint32_t> backward_start_;
  std::vector<std::uint32_t> backward_inputs_;  // N
};

}  // namespace sspc::engine
