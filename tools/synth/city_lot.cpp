#include "tools/synth/city_lot.hpp"

#include <algorithm>
#include <cmath>

#include "tools/synth/sample_random.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kLotSalt = 0x636974796C6F74ull;  // "citylot"
constexpr double kCorniceDepth = 0.6;                     // top band of the facade
constexpr double kParapetWidth = 0.3, kParapetHeight = 1.0;
constexpr double kRoofBoxHeight = 1.5;
constexpr double kWindowRecess = 0.18;
constexpr double kBalconyDepth = 1.0, kBalconyRail = 1.0, kBalconySlab = 0.18;
constexpr double kBalusterPitch = 0.12;

// Fractional part for non-negative t.
double fraction(double t) {
  return t - std::floor(t);
}

// Cornice: three stepped mouldings, deepest at the top.
double cornice_offset(double below_top) {
  if (below_top < 0.2) return 0.35;
  if (below_top < 0.45) return 0.25;
  return 0.1;
}

struct WindowShape {
  double half_width, sill, top;
};

// Every window is the bay's window give or take a few centimetres, drawn
// from its own stream so the variations are independent of the walk.
WindowShape window_shape(const CityLot& lot, int facade, int floor, int bay, double bay_width) {
  SplitMix64 rng(sample_key(lot.key ^ static_cast<std::uint64_t>(facade + 1),
                            static_cast<std::uint64_t>(floor), static_cast<std::uint64_t>(bay)));
  const bool shop = floor == 0;
  const double ratio = shop ? 0.8 : lot.facades[facade].window_ratio;
  WindowShape w;
  w.half_width = 0.5 * ratio * bay_width + rng.uniform(-0.03, 0.03);
  w.sill = (shop ? 0.4 : 0.9) + rng.uniform(-0.02, 0.02);
  w.top = 2.45 + rng.uniform(-0.02, 0.02);
  return w;
}

// Offset in front of the wall of one floor's bay, or NaN for plain wall.
double bay_offset(const CityLot& lot, int facade, int floor, int bay, double bay_width,
                  double across, double within) {
  const FacadeStyle& style = lot.facades[facade];
  if (style.balconies && floor > 0 && bay % 2 == 0 && std::abs(across) < 0.42 * bay_width) {
    if (within < kBalconySlab) return kBalconyDepth;
    // Balusters in front; between them the wall or window shows through.
    if (within < kBalconyRail && fraction(across / kBalusterPitch + 8.0) < 0.35)
      return kBalconyDepth;
  }
  const WindowShape w = window_shape(lot, facade, floor, bay, bay_width);
  const double ax = std::abs(across);
  if (ax < w.half_width && within > w.sill && within < w.top)
    return ax < 0.03 ? -0.05 : -kWindowRecess;  // glass, with a mullion
  if (ax < w.half_width + 0.05 && within > w.sill - 0.06 && within <= w.sill) return 0.05;
  return 0.0;
}

FacadeStyle make_style(SplitMix64& rng, double length) {
  FacadeStyle style;
  style.bays = std::max(2, static_cast<int>(std::lround(length / rng.uniform(2.6, 3.3))));
  style.window_ratio = rng.uniform(0.42, 0.6);
  style.balconies = rng.uniform() < 0.4;
  return style;
}

}  // namespace

double CityLot::ground_height(double x, double y) const {
  const double behind[kFacades] = {y - kKerbInset, kLotPitch - x - kKerbInset,
                                   kLotPitch - y - kKerbInset, x - kKerbInset};
  const double along[kFacades] = {x, y, x, y};
  if (*std::min_element(behind, behind + kFacades) < 0.0) return 0.0;  // roadway
  for (int side = 0; side < kFacades; ++side)
    if (std::abs(along[side] - bench_along[side]) < 0.9 && behind[side] > 0.75 &&
        behind[side] < 1.25)
      return kKerbHeight + kBenchHeight;
  return kKerbHeight;
}

double CityLot::roof_height(double x, double y) const {
  const double edge = std::min({x - footprint.x0, footprint.x1 - x, y - footprint.y0,
                                footprint.y1 - y});
  if (edge < kParapetWidth) return height + kParapetHeight;
  if (roof_box.contains(x, y)) return height + kRoofBoxHeight;
  return height;
}

double CityLot::facade_length(int facade) const {
  return facade % 2 == 0 ? footprint.x1 - footprint.x0 : footprint.y1 - footprint.y0;
}

double CityLot::facade_offset(int facade, double along, double up) const {
  const double below_top = height - up;
  if (below_top < kCorniceDepth) return cornice_offset(below_top);
  const double above_base = std::max(0.0, up - kKerbHeight);
  const int floor = std::min(floors - 1, static_cast<int>(above_base / kFloorHeight));
  const double within = above_base - floor * kFloorHeight;
  if (floor > 0 && within < 0.2) return 0.06;  // string course between floors
  const FacadeStyle& style = facades[facade];
  const double bay_width = facade_length(facade) / style.bays;
  const int bay = std::clamp(static_cast<int>(along / bay_width), 0, style.bays - 1);
  const double across = along - (bay + 0.5) * bay_width;
  return bay_offset(*this, facade, floor, bay, bay_width, across, within);
}

CityLot make_city_lot(std::uint64_t seed, std::uint64_t column, std::uint64_t row, double origin_x,
                      double origin_y) {
  CityLot lot;
  lot.key = sample_key(stream_key(seed, kLotSalt), row, column);
  SplitMix64 rng(lot.key);
  lot.origin_x = origin_x;
  lot.origin_y = origin_y;
  lot.footprint = {rng.uniform(5.5, 7.0), rng.uniform(5.5, 7.0), kLotPitch - rng.uniform(5.5, 7.0),
                   kLotPitch - rng.uniform(5.5, 7.0)};
  lot.floors = 3 + static_cast<int>(rng.next_u64() % 6);
  lot.height = kKerbHeight + lot.floors * kFloorHeight + kCorniceDepth;
  for (int f = 0; f < kFacades; ++f) lot.facades[f] = make_style(rng, lot.facade_length(f));
  const double box_w = rng.uniform(2.0, 4.0), box_d = rng.uniform(1.5, 3.0);
  const LotRect& fp = lot.footprint;
  const double bx = rng.uniform(fp.x0 + 1.5, fp.x1 - 1.5 - box_w);
  const double by = rng.uniform(fp.y0 + 1.5, fp.y1 - 1.5 - box_d);
  lot.roof_box = {bx, by, bx + box_w, by + box_d};
  for (double& b : lot.bench_along) b = 0.5 * kLotPitch + rng.uniform(-2.0, 2.0);
  return lot;
}

}  // namespace sspc::tools
