#pragma once
// Where a spinning sensor stood and how its spin axis leaned, from the
// points of its frame alone. Each laser of such a sensor sweeps a cone
// about the axis, so seen from the right place, with the axis right, the
// points' elevations gather into a few dozen sharp rings; from anywhere
// else they smear. The locator starts where the lines across the rings
// meet (each point's step to its neighbour along a ring is across the ray),
// takes the height at which both ends of those steps share an elevation,
// searches the tilt (a grid, then finer) for the most concentrated
// elevations, and keeps the result only when the elevations are rings at
// all and the sensor stands above the ground it sees.
//
// The estimate is a guess the sweep coder is then tried around: the
// encoder keeps sweeps only where they code smaller than cells, so a wrong
// guess costs encoding time, never bytes.
#include <optional>
#include <span>

#include "engine/codec/sensor_sweep.hpp"

namespace sspc::engine {

// Fewer points say too little of rings to place a sensor by.
inline constexpr std::size_t kMinLocatorPoints = 256;

// Where the sensor of the frame `xyz` (x, y, z triples) was, or nothing
// when the points show no rings (no spinning sensor's frame, or too few
// points). A tilt too small to matter comes back as none.
std::optional<SensorPose> locate_sensor(std::span<const double> xyz);

// How sharply the elevations of `xyz` seen from `pose` gather into rings of
// `bin` radians: the share of point pairs within a bin of each other, in
// (0, 1]. Exposed for tests and tuning.
double ring_concentration(std::span<const double> xyz, const SensorPose& pose, double bin);

}  // namespace sspc::engine
