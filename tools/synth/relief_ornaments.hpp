#pragma once
// Raised ornaments of the relief panel: a field of rosettes, a bead-and-reel
// moulding and a twisted rope moulding. Each repeats one motif with
// variations in size, rotation and petal count, which is the
// self-similarity a patch dictionary can exploit. Coordinates and heights
// are in metres in the panel's image plane; relief() is 0 outside a motif.
#include <array>

namespace sspc::tools {

struct RosetteShape {
  int petals = 6;
  double radius = 0.01;  // metres, petal tips at most this far out
  double rotation = 0;   // radians
  bool pointed = false;  // star facets instead of rounded petals
};

// Relief of one rosette at offset (u, v) from its centre.
double rosette_relief(double u, double v, const RosetteShape& shape);

// Two rows of four rosettes centred on the panel.
class RosetteField {
 public:
  RosetteField();
  double relief(double x, double y) const;
  // Reach of the field in y; relief() is 0 outside.
  static constexpr double kYMin = -0.024, kYMax = 0.036;

 private:
  static constexpr int kColumns = 4, kRows = 2;
  std::array<RosetteShape, kColumns * kRows> shapes_;
};

// Elongated beads alternating with pairs of thin discs along a band.
class BeadAndReel {
 public:
  double relief(double x, double y) const;
  static constexpr double kYCentre = 0.050, kHalfHeight = 0.0035;
};

// A half-round moulding cut by slanted grooves into strands.
class RopeMoulding {
 public:
  double relief(double x, double y) const;
  static constexpr double kYCentre = 0.041, kHalfHeight = 0.0025;
};

}  // namespace sspc::tools
