#pragma once
// Engraved ornaments: grooves cut along polylines. An inscription in a small
// stroke font (letters repeat, each with its own slight tilt and size, as a
// carver's would) and a meander frieze (one key pattern repeated along a
// band). Heights are in metres and never positive: these are cut into the base.
#include <string_view>
#include <vector>

namespace sspc::tools {

struct Segment2 {
  double ax, ay, bx, by;
};

// Euclidean distance from (x, y) to the closest of `segments`.
double distance_to_segments(double x, double y, const std::vector<Segment2>& segments);

// Strokes of a capital letter in a box 0.6 wide and 1 high (baseline y = 0);
// empty for a space or a letter the font lacks.
std::vector<Segment2> glyph_strokes(char letter);

class Inscription {
 public:
  // `text` is laid out centred on x = 0, baseline at `baseline`, letters
  // `cap_height` metres high.
  Inscription(std::string_view text, double baseline, double cap_height);
  double relief(double x, double y) const;
  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }

 private:
  struct Letter {
    std::vector<Segment2> strokes;  // in metres, relative to the letter centre
    double cx, cy;                  // letter centre
    double cos_tilt, sin_tilt;
    double depth, half_width;  // V groove
  };
  std::vector<Letter> letters_;
  double x_start_, advance_;
  double y_min_, y_max_;
};

class MeanderFrieze {
 public:
  MeanderFrieze();
  double relief(double x, double y) const;
  static constexpr double kYMin = -0.0645, kYMax = -0.0495;

 private:
  std::vector<Segment2> cell_;  // one key, metres, relative to the cell origin
};

}  // namespace sspc::tools
