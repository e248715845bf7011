#include "tools/synth/city_sheets.hpp"

#include <cmath>
#include <numbers>

#include "tools/synth/portable_math.hpp"

namespace sspc::tools {
namespace {

constexpr double kPoleBehindKerb = 0.5;
constexpr double kBollardInset = kKerbInset + 0.4;

CitySheet rectangle(CitySheetKind kind, double x0, double y0, double x1, double y1) {
  CitySheet s;
  s.kind = kind;
  s.x0 = x0;
  s.y0 = y0;
  s.u_length = x1 - x0;
  s.v_length = y1 - y0;
  return s;
}

CitySheet cylinder(double x, double y, double radius, double height, double base_z) {
  CitySheet s;
  s.kind = CitySheetKind::Cylinder;
  s.x0 = x;
  s.y0 = y;
  s.radius = radius;
  s.u_length = 2.0 * std::numbers::pi * radius;
  s.v_length = height;
  s.base_z = base_z;
  return s;
}

struct FacadeFrame {
  double start_x, start_y, dir_x, dir_y, normal_x, normal_y;
};

// Facades run counter-clockwise seen from above, starting at the south-west
// corner, so the outward normal is the direction turned clockwise.
FacadeFrame facade_frame(const LotRect& fp, int facade) {
  switch (facade) {
    case 0: return {fp.x0, fp.y0, 1, 0, 0, -1};
    case 1: return {fp.x1, fp.y0, 0, 1, 1, 0};
    case 2: return {fp.x1, fp.y1, -1, 0, 0, 1};
    default: return {fp.x0, fp.y1, 0, -1, -1, 0};
  }
}

SurfacePoint facade_point(const CityLot& lot, const CitySheet& sheet, double u, double v) {
  const FacadeFrame f = facade_frame(lot.footprint, sheet.facade);
  const double up = sheet.base_z + v;
  const double offset = lot.facade_offset(sheet.facade, u, up);
  SurfacePoint p;
  p.x = f.start_x + u * f.dir_x + offset * f.normal_x;
  p.y = f.start_y + u * f.dir_y + offset * f.normal_y;
  p.z = up;
  p.nx = f.normal_x;
  p.ny = f.normal_y;
  p.nz = 0;
  return p;
}

SurfacePoint cylinder_point(const CitySheet& sheet, double u, double v) {
  const double angle = u / sheet.radius;
  SurfacePoint p;
  p.nx = portable_cos(angle);
  p.ny = portable_sin(angle);
  p.nz = 0;
  p.x = sheet.x0 + sheet.radius * p.nx;
  p.y = sheet.y0 + sheet.radius * p.ny;
  p.z = sheet.base_z + v;
  return p;
}

}  // namespace

std::uint64_t CitySheet::weight() const {
  return static_cast<std::uint64_t>(std::llround(u_length * v_length * 1e4));
}

std::array<CitySheet, kLotSheets> lot_sheets(const CityLot& lot) {
  const LotRect& fp = lot.footprint;
  constexpr double P = kLotPitch;
  std::array<CitySheet, kLotSheets> s{};
  std::size_t n = 0;
  // Ground: the frame round the footprint, as four disjoint strips.
  s[n++] = rectangle(CitySheetKind::Ground, 0, 0, P, fp.y0);
  s[n++] = rectangle(CitySheetKind::Ground, 0, fp.y1, P, P);
  s[n++] = rectangle(CitySheetKind::Ground, 0, fp.y0, fp.x0, fp.y1);
  s[n++] = rectangle(CitySheetKind::Ground, fp.x1, fp.y0, P, fp.y1);
  s[n++] = rectangle(CitySheetKind::Roof, fp.x0, fp.y0, fp.x1, fp.y1);
  for (int f = 0; f < kFacades; ++f) {
    CitySheet facade;
    facade.kind = CitySheetKind::Facade;
    facade.facade = f;
    facade.u_length = lot.facade_length(f);
    facade.v_length = lot.height - kKerbHeight;
    facade.base_z = kKerbHeight;
    s[n++] = facade;
  }
  // Lamp poles a quarter and three quarters along each street side.
  constexpr double kPole = kKerbInset + kPoleBehindKerb;
  for (const double along : {0.25 * P, 0.75 * P}) {
    s[n++] = cylinder(along, kPole, kPoleRadius, kPoleHeight, kKerbHeight);
    s[n++] = cylinder(P - kPole, along, kPoleRadius, kPoleHeight, kKerbHeight);
    s[n++] = cylinder(along, P - kPole, kPoleRadius, kPoleHeight, kKerbHeight);
    s[n++] = cylinder(kPole, along, kPoleRadius, kPoleHeight, kKerbHeight);
  }
  // Bollards at the sidewalk corners.
  for (const double bx : {kBollardInset, P - kBollardInset})
    for (const double by : {kBollardInset, P - kBollardInset})
      s[n++] = cylinder(bx, by, kBollardRadius, kBollardHeight, kKerbHeight);
  return s;
}

SurfacePoint sheet_point(const CityLot& lot, const CitySheet& sheet, double u, double v) {
  switch (sheet.kind) {
    case CitySheetKind::Ground: {
      const double x = sheet.x0 + u, y = sheet.y0 + v;
      return {x, y, lot.ground_height(x, y), 0, 0, 1};
    }
    case CitySheetKind::Roof: {
      const double x = sheet.x0 + u, y = sheet.y0 + v;
      return {x, y, lot.roof_height(x, y), 0, 0, 1};
    }
    case CitySheetKind::Facade: return facade_point(lot, sheet, u, v);
    case CitySheetKind::Cylinder: return cylinder_point(sheet, u, v);
  }
  return {};
}

}  // namespace sspc::tools
