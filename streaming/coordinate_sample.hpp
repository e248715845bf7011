#pragma once
// A sample of a point set that follows from the set alone: a point is kept
// when a hash of its coordinates falls below a threshold, and the threshold
// halves whenever more than the budget are kept. So the sample holds every
// point whose hash is below 2^(64 - level), at the lowest level at which
// those number at most the budget: the same whatever order the points come
// in, and however the input is cut into files or into the shares of
// several processes (merge the members' samples). Pass 1's probe, from
// which the halo width is chosen, is one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/point_block.hpp"

namespace sspc::streaming {

// A hash of a point's coordinates as stored (a zero's sign left out).
std::uint64_t coordinate_hash(const double* xyz);

class CoordinateSample {
 public:
  explicit CoordinateSample(std::size_t budget) : budget_(budget) {}

  // Offers a point whose coordinate_hash is `hash`.
  void offer(const double* xyz, std::uint64_t hash);
  // Offers every point of `block` (all finite).
  void offer_all(const io::PointBlock& block);
  // Keeps only what a sample at `level` or above keeps.
  void raise_to(int level);
  // Offers every point of `other`, raised to the higher level of the two.
  void merge(const CoordinateSample& other);

  // Halvings of the threshold so far: the sample keeps 2^-level of the set.
  int level() const { return level_; }
  std::size_t budget() const { return budget_; }
  double kept_fraction() const;
  std::size_t size() const { return hashes_.size(); }
  // The kept points sorted by their hash, ties by coordinates: an order
  // that follows from the set too, and spreads a stride over the extent.
  io::PointBlock points() const;

 private:
  bool keeps(std::uint64_t hash) const { return level_ == 0 || (hash >> (64 - level_)) == 0; }
  void thin();  // raises the level until the sample fits its budget

  std::size_t budget_;
  int level_ = 0;
  std::vector<std::uint64_t> hashes_;
  std::vector<double> xyz_;
};

}  // namespace sspc::streaming
