#pragma once
// What a simulated range scanner sees: a surface given as depth over the
// scanner's image plane. The scanner looks down the -z axis orthographically;
// (x, y) is the image plane and height(x, y) the z of the first surface hit.
// A scene only describes geometry; sampling, noise, holes and outliers are
// the scanner's (range_scan.hpp), so another scene reuses all of that.
#include <string>

namespace sspc::tools {

struct PlaneRect {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;

  double width() const { return x_max - x_min; }
  double height() const { return y_max - y_min; }
};

struct HeightRange {
  double lo = 0, hi = 0;
};

class HeightScene {
 public:
  virtual ~HeightScene() = default;

  virtual std::string name() const = 0;
  // Image-plane rectangle the scan grid covers; covers() is false outside.
  virtual PlaneRect extent() const = 0;
  // Whether the ray through (x, y) hits the object (its outline).
  virtual bool covers(double x, double y) const = 0;
  // z of the surface at (x, y); only meaningful where covers() holds.
  virtual double height(double x, double y) const = 0;
  // A z band inside the surface's own z range: off-surface returns
  // (outliers) are kept in it so they never stretch the bounding box.
  virtual HeightRange outlier_band() const = 0;
};

}  // namespace sspc::tools
