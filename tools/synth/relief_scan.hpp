#pragma once
// The `relief` synthetic cloud: a range scan of the carved panel of
// relief_scene.hpp, produced block by block with memory independent of the
// point count. The same seed gives the same points on every machine.
#include <cstddef>
#include <cstdint>

#include "io/point_block.hpp"
#include "tools/synth/range_scan.hpp"
#include "tools/synth/relief_scene.hpp"

namespace sspc::tools {

struct ReliefScanOptions {
  std::uint64_t points = 0;  // exactly this many come out, in [1, kMaxScanPoints]
  std::uint64_t seed = 1;
  double noise = -1;  // sigma along the view direction in metres; negative: default
};

class ReliefScanGenerator {
 public:
  // Throws sspc::Error(InvalidArgument) for a point count or noise out of range.
  explicit ReliefScanGenerator(const ReliefScanOptions& options);
  // The scan refers to the scene it owns, so the generator stays in place.
  ReliefScanGenerator(const ReliefScanGenerator&) = delete;
  ReliefScanGenerator& operator=(const ReliefScanGenerator&) = delete;

  // Replaces the contents of `block` with the next up to `max_points`
  // points; returns how many, 0 at the end.
  std::size_t next(io::PointBlock& block, std::size_t max_points) {
    return scan_.next(block, max_points);
  }

  std::uint64_t points() const { return scan_.points(); }
  double spacing() const { return scan_.spacing(); }
  double noise() const { return scan_.noise(); }
  const ReliefScene& scene() const { return scene_; }
  const RangeScan& scan() const { return scan_; }

 private:
  ReliefScene scene_;
  RangeScan scan_;
};

}  // namespace sspc::tools
