#pragma once
// One lot of the synthetic city: a square cell of kLotPitch metres holding a
// street frame (roadway, kerb, sidewalk with furniture) around one block of
// building. Everything about a lot follows from (seed, column, row), so a lot
// can be rebuilt anywhere in the walk without remembering the others.
//
// Lot-local frame: x, y in [0, kLotPitch], z up, z = 0 on the roadway.
// Facades repeat one bay (window, sill, optional balcony) across floors and
// bays with per-window variations of a few centimetres, so patches of a
// facade are self-similar without being copies.
#include <array>
#include <cstdint>

namespace sspc::tools {

inline constexpr double kLotPitch = 32.0;     // lot side, metres
inline constexpr double kKerbInset = 3.5;     // roadway half-width inside a lot
inline constexpr double kKerbHeight = 0.15;   // sidewalk above roadway
inline constexpr double kFloorHeight = 3.2;
inline constexpr double kPoleHeight = 6.0, kPoleRadius = 0.07;
inline constexpr double kBollardHeight = 0.9, kBollardRadius = 0.1;
inline constexpr double kBenchHeight = 0.45;
inline constexpr int kFacades = 4;  // south, east, north, west

struct LotRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

struct FacadeStyle {
  int bays = 1;              // window bays across the facade
  double window_ratio = 0.5; // window width / bay width
  bool balconies = false;    // on every other bay above the ground floor
};

struct CityLot {
  std::uint64_t key = 0;   // the lot's own random stream
  double origin_x = 0, origin_y = 0;  // world position of the lot's (0, 0)
  LotRect footprint;       // building, lot-local
  int floors = 1;
  double height = 0;       // roof level above the roadway
  std::array<FacadeStyle, kFacades> facades{};
  LotRect roof_box;        // plant room on the roof, lot-local
  std::array<double, kFacades> bench_along{};  // bench centre along each street side

  // Surface heights in lot-local coordinates.
  double ground_height(double x, double y) const;
  double roof_height(double x, double y) const;
  // Offset of facade `facade` along its outward normal at (along, up):
  // negative in window recesses, positive on sills, balconies, cornice.
  double facade_offset(int facade, double along, double up) const;
  double facade_length(int facade) const;
};

CityLot make_city_lot(std::uint64_t seed, std::uint64_t column, std::uint64_t row, double origin_x,
                      double origin_y);

}  // namespace sspc::tools
