#pragma once
// The surfaces of a city lot as parametric sheets, each sampled on its own
// grid: a mobile or airborne scanner sees ground and roofs from above and
// facades and poles from the side, so no single height field holds them.
// A sheet maps (u, v) in [0, u_length) x [0, v_length), both in metres of
// surface, to a point and its unit normal; its area weights its share of
// the lot's points, so the density is about even over all surfaces.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tools/synth/city_lot.hpp"

namespace sspc::tools {

enum class CitySheetKind { Ground, Roof, Facade, Cylinder };

struct CitySheet {
  CitySheetKind kind = CitySheetKind::Ground;
  int facade = 0;          // Facade: south, east, north, west
  double x0 = 0, y0 = 0;   // Ground, Roof: rectangle corner; Cylinder: axis
  double u_length = 0, v_length = 0;  // Cylinder: u is arc length round it
  double radius = 0;       // Cylinder
  double base_z = 0;       // Facade, Cylinder: z at v = 0

  // Area in square centimetres, the integer weight of the sheet's share.
  std::uint64_t weight() const;
};

struct SurfacePoint {
  double x = 0, y = 0, z = 0;     // lot-local
  double nx = 0, ny = 0, nz = 1;  // outward unit normal
};

// 4 ground strips, the roof, 4 facades, 8 lamp poles, 4 bollards.
inline constexpr std::size_t kLotSheets = 21;

std::array<CitySheet, kLotSheets> lot_sheets(const CityLot& lot);

SurfacePoint sheet_point(const CityLot& lot, const CitySheet& sheet, double u, double v);

}  // namespace sspc::tools
