#include "tools/synth/city_scene.hpp"

namespace sspc::tools {

CityScene::CityScene(std::uint64_t seed, std::uint64_t lots_per_side)
    : seed_(seed), lots_per_side_(lots_per_side) {}

PlaneRect CityScene::extent() const {
  const double half = 0.5 * static_cast<double>(lots_per_side_) * kLotPitch;
  return {-half, half, -half, half};
}

CityLot CityScene::lot(std::uint64_t index) const {
  const std::uint64_t row = index / lots_per_side_, column = index % lots_per_side_;
  const PlaneRect e = extent();
  return make_city_lot(seed_, column, row, e.x_min + static_cast<double>(column) * kLotPitch,
                       e.y_min + static_cast<double>(row) * kLotPitch);
}

}  // namespace sspc::tools
