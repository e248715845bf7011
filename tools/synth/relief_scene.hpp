#pragma once
// A carved stone panel about 0.19 m x 0.14 m: a gently curved base (a
// shallow cylinder across x with a slight rise towards the ends in y, so a
// saddle) with, from top to bottom, a bead-and-reel moulding, a rope
// moulding, a field of eight rosettes, an inscription and a meander frieze.
// The outline is an arched tablet with wavy sides, rounded lower corners and
// a broken upper-left corner. Units are metres; the scanner looks down z.
#include <string>

#include "tools/synth/height_scene.hpp"
#include "tools/synth/relief_ornaments.hpp"
#include "tools/synth/relief_strokes.hpp"

namespace sspc::tools {

class ReliefScene final : public HeightScene {
 public:
  ReliefScene();

  std::string name() const override { return "relief"; }
  PlaneRect extent() const override;
  bool covers(double x, double y) const override;
  double height(double x, double y) const override { return base(x, y) + relief(x, y); }
  HeightRange outlier_band() const override;

  // The curved panel before carving.
  double base(double x, double y) const;
  // What the carving adds to the base: 0 on the plain parts of the panel.
  double relief(double x, double y) const;

 private:
  RosetteField rosettes_;
  BeadAndReel beads_;
  RopeMoulding rope_;
  Inscription inscription_;
  MeanderFrieze meander_;
};

}  // namespace sspc::tools
