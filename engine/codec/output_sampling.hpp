#pragma once
// How densely a decode samples a tile's surface and keeps its direct
// points (docs/library.md, "Decoding at another density"):
// - Stored: each patch on the lattice the encoder stored for it (the
//   input's local density), every direct point.
// - Scaled: each patch's stored step times `value`, so every region keeps
//   its density relative to the rest, over value²; the direct points are
//   thinned by the same factor. What a spacing in the input's own measure
//   asks for.
// - Uniform: one lattice step `value` (file units) everywhere, the direct
//   points thinned to a cubic lattice of it. What a density in points per
//   unit area asks for.
namespace sspc::engine {

struct OutputSampling {
  enum class Kind { Stored, Scaled, Uniform };
  Kind kind = Kind::Stored;
  double value = 1;  // positive and finite

  static OutputSampling stored() { return {}; }
  static OutputSampling scaled(double factor) { return {Kind::Scaled, factor}; }
  static OutputSampling uniform(double step) { return {Kind::Uniform, step}; }
  bool is_stored() const { return kind == Kind::Stored; }
};

}  // namespace sspc::engine
