#pragma once
// The street a car-mounted spinning LiDAR sees (spinning_scan.hpp), in the
// sensor's own frame: the sensor at the origin, x forward along the street,
// y to the left, z up, metres, the roadway 1.73 m below.
//
// Everything is a plane, an axis-aligned box or a vertical cylinder, so a
// ray is intersected exactly, with IEEE basic operations and sqrt alone:
// the roadway; a raised sidewalk on each side behind its kerb; blocks of
// building with their own setback, height and grid of recessed windows;
// cars parked along the kerbs and a few in the lanes; lamp poles and trees
// (a trunk under a crown) on the sidewalks. The layout follows from the
// seed alone and holds a fixed number of objects whatever the scan's size.
//
// A beam from the z axis (as every beam of the sensor is) can only meet the
// objects whose footprints' bearings cover its own, so such beams test the
// objects of their bearing sector only: the same hit as testing them all,
// found a good deal faster.
#include <cstdint>
#include <limits>
#include <vector>

namespace sspc::tools {

inline constexpr double kStreetGroundZ = -1.73;  // roadway below the sensor (HDL-64E on a car)
inline constexpr double kStreetKerbHeight = 0.15;
// Objects stand along x in [-kStreetReach, kStreetReach], past any range a
// scan can reach; beyond lies open ground.
inline constexpr double kStreetReach = 90.0;

enum class StreetSurface : std::uint8_t { Road, Sidewalk, Facade, Glass, Car, Pole, Foliage };

// A ray from `origin` along the unit vector `direction`.
struct StreetRay {
  double origin[3];
  double direction[3];
};

struct StreetHit {
  double range = std::numeric_limits<double>::infinity();  // along the ray; infinite: a miss
  // Length of the ray inside the object past the hit, where the object lets
  // light in (foliage); 0 for solid surfaces.
  double depth = 0;
  StreetSurface surface = StreetSurface::Road;

  bool hit() const { return range < std::numeric_limits<double>::infinity(); }
};

struct StreetBox {
  double lo[3], hi[3];
  StreetSurface surface;
};

struct StreetCylinder {
  double x, y, radius, z0, z1;
  StreetSurface surface;
};

// A block of building with a grid of recessed windows on its street face.
struct StreetBuilding {
  StreetBox box;
  int side = 1;  // +1 on the left (face at y = box.lo[1]), -1 on the right (y = box.hi[1])
  double floor_height = 3, bay_width = 3;
  double window_width = 1.5, sill = 0.9, window_height = 1.4;
  double recess = 0.2;  // depth of the window behind the face

  double face_y() const { return side > 0 ? box.lo[1] : box.hi[1]; }
};

class StreetScene {
 public:
  explicit StreetScene(std::uint64_t seed);

  // The first surface along `ray` within `max_range`, or a miss.
  StreetHit cast(const StreetRay& ray, double max_range) const;
  // The same, testing every object whatever the ray's bearing.
  StreetHit cast_all(const StreetRay& ray, double max_range) const;

  // Kerb line of the left (side > 0) or right sidewalk, |y| in metres.
  double kerb(int side) const { return side > 0 ? kerb_left_ : kerb_right_; }
  const std::vector<StreetBuilding>& buildings() const { return buildings_; }
  const std::vector<StreetBox>& boxes() const { return boxes_; }
  const std::vector<StreetCylinder>& cylinders() const { return cylinders_; }

 private:
  void lay_side(std::uint64_t key, int side);
  void lay_buildings(std::uint64_t key, int side);
  void lay_parked_cars(std::uint64_t key, int side);
  void lay_kerbside(std::uint64_t key, int side);
  void lay_traffic(std::uint64_t key);
  void add_car(double x, double y, double length, double width, double roof);
  void index_bearings();

  // Objects of one bearing sector by index, in increasing order so that
  // ties between equally near hits go the same way as among all objects.
  struct Sector {
    std::vector<std::uint32_t> boxes, buildings, cylinders;
  };
  StreetHit cast_among(const StreetRay& ray, double max_range, const Sector& objects) const;

  double kerb_left_ = 6, kerb_right_ = 5;
  std::vector<StreetBuilding> buildings_;
  std::vector<StreetBox> boxes_;  // sidewalks and car bodies
  std::vector<StreetCylinder> cylinders_;
  Sector everything_;
  std::vector<Sector> sectors_;
};

}  // namespace sspc::tools
