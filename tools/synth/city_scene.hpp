#pragma once
// The synthetic city: a square of lots_per_side x lots_per_side lots of
// kLotPitch metres (city_lot.hpp), centred on the origin of x and y with
// z = 0 on the roadway, so float coordinates keep sub-millimetre precision
// up to several kilometres out. The scene is geometry only; how many points
// land where is the scan's business (city_scan.hpp).
#include <cstdint>

#include "tools/synth/city_lot.hpp"
#include "tools/synth/height_scene.hpp"

namespace sspc::tools {

class CityScene {
 public:
  CityScene(std::uint64_t seed, std::uint64_t lots_per_side);

  std::uint64_t lots_per_side() const { return lots_per_side_; }
  std::uint64_t lot_count() const { return lots_per_side_ * lots_per_side_; }
  // Ground-plane extent of the city, metres.
  PlaneRect extent() const;
  // Lot `index` in row-major order, rebuilt from the seed.
  CityLot lot(std::uint64_t index) const;

 private:
  std::uint64_t seed_;
  std::uint64_t lots_per_side_;
};

}  // namespace sspc::tools
