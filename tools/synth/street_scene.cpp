#include "tools/synth/street_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "tools/synth/portable_math.hpp"
#include "tools/synth/sample_random.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kStreetSalt = 0x7374726565747363ull;  // "streetsc"
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Sidewalks run past any reachable range, out to |y| = kSidewalkFar.
constexpr double kSidewalkReach = 1000.0, kSidewalkFar = 200.0;
constexpr double kBuildingDepth = 12.0;
constexpr double kParkingSlot = 6.5;    // slot pitch along a kerb
constexpr double kParkingShare = 0.45;  // of the slots taken
constexpr double kParkedInset = 1.1;    // car centre inside the kerb
constexpr double kKerbsideInset = 0.7;  // poles and trunks behind the kerb
constexpr double kPoleRadius = 0.08;
constexpr double kTreeShare = 0.55;     // of the kerbside columns
constexpr double kCarClearance = 0.25;  // under the body the road shows
// Bearing sectors of the index, and how far past its footprint's bearings
// an object is listed: far more than the rounding of any bearing.
constexpr int kSectors = 1024;
constexpr int kSectorMargin = 1;

// Purposes of the layout's streams, so that, say, a change to the cars
// leaves the buildings where they were.
enum Stream : std::uint64_t { kKerbs, kBuildings, kCars, kKerbside, kTraffic };

// Where a ray is inside a box: from `enter` to `leave`, entering through a
// face normal to `enter_axis` and leaving through one normal to `leave_axis`.
struct BoxCrossing {
  double enter = -kInfinity, leave = kInfinity;
  int enter_axis = 0, leave_axis = 0;
};

// Slab test; false when the ray misses the box or starts inside it.
bool cross_box(const StreetRay& ray, const double lo[3], const double hi[3], BoxCrossing& c) {
  c = BoxCrossing{};
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis], d = ray.direction[axis];
    if (d == 0.0) {
      if (o < lo[axis] || o > hi[axis]) return false;
      continue;
    }
    double near = (lo[axis] - o) / d, far = (hi[axis] - o) / d;
    if (near > far) std::swap(near, far);
    if (near > c.enter) {
      c.enter = near;
      c.enter_axis = axis;
    }
    if (far < c.leave) {
      c.leave = far;
      c.leave_axis = axis;
    }
  }
  return c.enter <= c.leave && c.enter > 0.0;
}

// Entry into a solid vertical cylinder, through its side or a cap; the
// ray's span inside the infinite cylinder meets its span between the caps.
bool cross_cylinder(const StreetRay& ray, const StreetCylinder& c, double& enter, double& leave) {
  const double px = ray.origin[0] - c.x, py = ray.origin[1] - c.y;
  const double dx = ray.direction[0], dy = ray.direction[1], dz = ray.direction[2];
  const double a = dx * dx + dy * dy;
  const double b = 2.0 * (dx * px + dy * py);
  const double k = px * px + py * py - c.radius * c.radius;
  if (a == 0.0) {
    if (k > 0.0) return false;
    enter = -kInfinity;
    leave = kInfinity;
  } else {
    const double discriminant = b * b - 4.0 * a * k;
    if (discriminant < 0.0) return false;
    const double root = std::sqrt(discriminant);
    enter = (-b - root) / (2.0 * a);
    leave = (-b + root) / (2.0 * a);
  }
  const double oz = ray.origin[2];
  if (dz == 0.0) {
    if (oz < c.z0 || oz > c.z1) return false;
  } else {
    double near = (c.z0 - oz) / dz, far = (c.z1 - oz) / dz;
    if (near > far) std::swap(near, far);
    enter = std::max(enter, near);
    leave = std::min(leave, far);
  }
  return enter <= leave && enter > 0.0;
}

// The window recess of `b` around the point (x, z) of its face, if any.
bool window_at(const StreetBuilding& b, double x, double z, double lo[3], double hi[3]) {
  const double along = x - b.box.lo[0], up = z - kStreetGroundZ;
  const double storey = std::floor(up / b.floor_height);
  const double bay = std::floor(along / b.bay_width);
  const double floors = std::floor((b.box.hi[2] - kStreetGroundZ) / b.floor_height);
  const double bays = std::floor((b.box.hi[0] - b.box.lo[0]) / b.bay_width + 0.5);
  if (storey < 0.0 || storey >= floors || bay < 0.0 || bay >= bays) return false;
  const double centre = b.box.lo[0] + (bay + 0.5) * b.bay_width;
  lo[0] = centre - 0.5 * b.window_width;
  hi[0] = centre + 0.5 * b.window_width;
  lo[2] = kStreetGroundZ + storey * b.floor_height + b.sill;
  hi[2] = lo[2] + b.window_height;
  if (x < lo[0] || x >= hi[0] || z < lo[2] || z >= hi[2]) return false;
  const double face = b.face_y(), back = face + b.side * b.recess;
  lo[1] = std::min(face, back);
  hi[1] = std::max(face, back);
  return true;
}

// A hit on the building, inside a window recess when the face is hit
// there: the ray then goes on to the glass or a jamb, sill or lintel.
StreetHit hit_building(const StreetRay& ray, const StreetBuilding& b) {
  BoxCrossing c;
  if (!cross_box(ray, b.box.lo, b.box.hi, c)) return {};
  if (c.enter_axis != 1) return {c.enter, 0.0, StreetSurface::Facade};
  const double x = ray.origin[0] + c.enter * ray.direction[0];
  const double z = ray.origin[2] + c.enter * ray.direction[2];
  double lo[3], hi[3];
  if (!window_at(b, x, z, lo, hi)) return {c.enter, 0.0, StreetSurface::Facade};
  BoxCrossing recess;
  cross_box(ray, lo, hi, recess);  // the ray is in the recess past the face
  const double range = std::max(recess.leave, c.enter);
  return {range, 0.0, recess.leave_axis == 1 ? StreetSurface::Glass : StreetSurface::Facade};
}

void keep_nearest(StreetHit& best, const StreetHit& candidate) {
  if (candidate.range < best.range) best = candidate;
}

int sector_of(double bearing) {
  const double turn = (bearing + std::numbers::pi) / (2.0 * std::numbers::pi);
  const int sector = static_cast<int>(std::floor(turn * kSectors));
  return ((sector % kSectors) + kSectors) % kSectors;
}

// Sectors a footprint [x0, x1] x [y0, y1] spans seen from the z axis, as a
// first sector and a count; all of them when it reaches the axis.
std::pair<int, int> footprint_sectors(double x0, double y0, double x1, double y1) {
  if (x0 <= 0.0 && x1 >= 0.0 && y0 <= 0.0 && y1 >= 0.0) return {0, kSectors};
  // Bearings of the corners about the centre's, which they stay within pi of.
  const double centre = portable_atan2(0.5 * (y0 + y1), 0.5 * (x0 + x1));
  double lo = 0, hi = 0;
  for (const double x : {x0, x1})
    for (const double y : {y0, y1}) {
      double turn = portable_atan2(y, x) - centre;
      if (turn > std::numbers::pi) turn -= 2.0 * std::numbers::pi;
      if (turn < -std::numbers::pi) turn += 2.0 * std::numbers::pi;
      lo = std::min(lo, turn);
      hi = std::max(hi, turn);
    }
  const int first = sector_of(centre + lo);
  int span = sector_of(centre + hi) - first;
  if (span < 0) span += kSectors;  // across the bearing of pi
  return {first - kSectorMargin, std::min(span + 2 * kSectorMargin + 1, kSectors)};
}

}  // namespace

StreetScene::StreetScene(std::uint64_t seed) {
  const std::uint64_t key = stream_key(seed, kStreetSalt);
  SplitMix64 kerbs(sample_key(key, 0, kKerbs));
  // The car drives in the right-hand lane of a street with parking on both
  // sides, so the left kerb is the farther one.
  kerb_left_ = kerbs.uniform(5.5, 6.5);
  kerb_right_ = kerbs.uniform(4.5, 5.5);
  lay_side(key, 1);
  lay_side(key, -1);
  lay_traffic(key);
  index_bearings();
}

void StreetScene::index_bearings() {
  sectors_.assign(kSectors, Sector{});
  const auto list = [&](double x0, double y0, double x1, double y1, auto member,
                        std::uint32_t index) {
    (everything_.*member).push_back(index);
    const auto [first, count] = footprint_sectors(x0, y0, x1, y1);
    for (int k = 0; k < count; ++k)
      (sectors_[static_cast<std::size_t>((first + k + kSectors) % kSectors)].*member)
          .push_back(index);
  };
  for (std::uint32_t i = 0; i < boxes_.size(); ++i) {
    const StreetBox& b = boxes_[i];
    list(b.lo[0], b.lo[1], b.hi[0], b.hi[1], &Sector::boxes, i);
  }
  for (std::uint32_t i = 0; i < buildings_.size(); ++i) {
    const StreetBox& b = buildings_[i].box;
    list(b.lo[0], b.lo[1], b.hi[0], b.hi[1], &Sector::buildings, i);
  }
  for (std::uint32_t i = 0; i < cylinders_.size(); ++i) {
    const StreetCylinder& c = cylinders_[i];
    list(c.x - c.radius, c.y - c.radius, c.x + c.radius, c.y + c.radius, &Sector::cylinders, i);
  }
}

void StreetScene::lay_side(std::uint64_t key, int side) {
  const double kerb = this->kerb(side);
  StreetBox sidewalk{
      {-kSidewalkReach, side > 0 ? kerb : -kSidewalkFar, kStreetGroundZ - 1.0},
      {kSidewalkReach, side > 0 ? kSidewalkFar : -kerb, kStreetGroundZ + kStreetKerbHeight},
      StreetSurface::Sidewalk};
  boxes_.push_back(sidewalk);
  lay_buildings(key, side);
  lay_parked_cars(key, side);
  lay_kerbside(key, side);
}

// Blocks follow one another along the street, now and then with a gap (a
// drive or a lane) through which the ground beyond shows.
void StreetScene::lay_buildings(std::uint64_t key, int side) {
  SplitMix64 rng(sample_key(key, static_cast<std::uint64_t>(side + 1), kBuildings));
  double x = -kStreetReach - rng.uniform(0.0, 20.0);
  while (x < kStreetReach) {
    StreetBuilding b;
    b.side = side;
    const double length = rng.uniform(12.0, 35.0);
    // At least 3 m of sidewalk, so trees' crowns stay clear of the face.
    const double setback = this->kerb(side) + rng.uniform(3.0, 8.0);
    const double height = rng.uniform(6.0, 22.0);
    const double near = side > 0 ? setback : -setback - kBuildingDepth;
    b.box = {{x, near, kStreetGroundZ - 1.0},
             {x + length, near + kBuildingDepth, kStreetGroundZ + height},
             StreetSurface::Facade};
    b.floor_height = rng.uniform(2.9, 3.4);
    b.bay_width = length / std::max(1.0, std::floor(length / rng.uniform(2.4, 3.6)));
    b.window_width = rng.uniform(0.4, 0.65) * b.bay_width;
    b.sill = rng.uniform(0.8, 1.0);
    b.window_height = rng.uniform(1.2, 1.6);
    b.recess = rng.uniform(0.15, 0.3);
    buildings_.push_back(b);
    x += length;
    if (rng.uniform() < 0.3) x += rng.uniform(3.0, 10.0);
  }
}

// A car is a body on its wheels' clearance with a narrower, shorter cabin.
void StreetScene::add_car(double x, double y, double length, double width, double roof) {
  const double g = kStreetGroundZ;
  boxes_.push_back({{x - 0.5 * length, y - 0.5 * width, g + kCarClearance},
                    {x + 0.5 * length, y + 0.5 * width, g + 0.95},
                    StreetSurface::Car});
  const double cabin = 0.55 * length, inset = 0.08;
  boxes_.push_back({{x - 0.55 * cabin, y - 0.5 * width + inset, g + 0.95},
                    {x + 0.45 * cabin, y + 0.5 * width - inset, g + roof},
                    StreetSurface::Car});
}

void StreetScene::lay_parked_cars(std::uint64_t key, int side) {
  SplitMix64 rng(sample_key(key, static_cast<std::uint64_t>(side + 1), kCars));
  const double y = side * (this->kerb(side) - kParkedInset);
  for (double slot = -kStreetReach; slot < kStreetReach; slot += kParkingSlot) {
    const bool taken = rng.uniform() < kParkingShare;
    const double shift = rng.uniform(-0.8, 0.8);
    const double length = rng.uniform(3.9, 4.7), width = rng.uniform(1.7, 1.85);
    const double roof = rng.uniform(1.4, 1.55);
    if (taken) add_car(slot + 0.5 * kParkingSlot + shift, y, length, width, roof);
  }
}

void StreetScene::lay_kerbside(std::uint64_t key, int side) {
  SplitMix64 rng(sample_key(key, static_cast<std::uint64_t>(side + 1), kKerbside));
  const double y = side * (this->kerb(side) + kKerbsideInset);
  const double g = kStreetGroundZ;
  for (double x = -kStreetReach + rng.uniform(0.0, 10.0); x < kStreetReach;
       x += rng.uniform(9.0, 18.0)) {
    if (rng.uniform() >= kTreeShare) {
      cylinders_.push_back({x, y, kPoleRadius, g, g + rng.uniform(5.0, 8.0), StreetSurface::Pole});
      continue;
    }
    const double trunk_top = g + rng.uniform(2.2, 3.0);
    cylinders_.push_back({x, y, rng.uniform(0.12, 0.2), g, trunk_top, StreetSurface::Pole});
    const double crown = rng.uniform(1.2, 2.2);
    cylinders_.push_back(
        {x, y, crown, trunk_top - 0.3, trunk_top + rng.uniform(2.5, 4.5), StreetSurface::Foliage});
  }
}

// Usually a car ahead in the lane and sometimes one behind: the shadows
// they cast are part of what such scans look like.
void StreetScene::lay_traffic(std::uint64_t key) {
  SplitMix64 rng(sample_key(key, 0, kTraffic));
  const bool ahead = rng.uniform() < 0.7;
  const double ahead_x = rng.uniform(9.0, 30.0), ahead_y = rng.uniform(-0.3, 0.3);
  const bool behind = rng.uniform() < 0.5;
  const double behind_x = -rng.uniform(9.0, 25.0), behind_y = rng.uniform(-0.3, 0.3);
  if (ahead) add_car(ahead_x, ahead_y, 4.4, 1.8, 1.5);
  if (behind) add_car(behind_x, behind_y, 4.6, 1.85, 1.45);
}

StreetHit StreetScene::cast(const StreetRay& ray, double max_range) const {
  const bool on_axis = ray.origin[0] == 0.0 && ray.origin[1] == 0.0;
  const bool vertical = ray.direction[0] == 0.0 && ray.direction[1] == 0.0;
  if (!on_axis || vertical) return cast_among(ray, max_range, everything_);
  const int sector = sector_of(portable_atan2(ray.direction[1], ray.direction[0]));
  return cast_among(ray, max_range, sectors_[static_cast<std::size_t>(sector)]);
}

StreetHit StreetScene::cast_all(const StreetRay& ray, double max_range) const {
  return cast_among(ray, max_range, everything_);
}

StreetHit StreetScene::cast_among(const StreetRay& ray, double max_range,
                                  const Sector& objects) const {
  StreetHit best;
  const double dz = ray.direction[2];
  if (dz < 0.0) best = {(kStreetGroundZ - ray.origin[2]) / dz, 0.0, StreetSurface::Road};
  BoxCrossing c;
  for (const std::uint32_t i : objects.boxes) {
    const StreetBox& box = boxes_[i];
    if (cross_box(ray, box.lo, box.hi, c)) keep_nearest(best, {c.enter, 0.0, box.surface});
  }
  for (const std::uint32_t i : objects.buildings)
    keep_nearest(best, hit_building(ray, buildings_[i]));
  double enter = 0, leave = 0;
  for (const std::uint32_t i : objects.cylinders) {
    const StreetCylinder& cylinder = cylinders_[i];
    if (cross_cylinder(ray, cylinder, enter, leave))
      keep_nearest(best, {enter, cylinder.surface == StreetSurface::Foliage ? leave - enter : 0.0,
                          cylinder.surface});
  }
  if (best.range > max_range) return {};
  return best;
}

}  // namespace sspc::tools
