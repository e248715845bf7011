#pragma once
// numpy arrays to the library's points and back. Inputs are read in place
// when their layout allows (C-contiguous, native byte order, a type the
// library stores): only other arrays are converted, into a copy. Outputs
// take over the library's vectors: no copy either way.
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "sspc/points.hpp"

namespace sspc::python {

namespace py = pybind11;

// The arrays a PointsView reads, kept alive with it.
struct HeldPoints {
  py::array xyz;
  std::vector<py::array> attributes;
  PointsView view;
};

// xyz: N x 3 (any real type; float64 C-contiguous is read in place).
// attributes: None or a mapping of name to N values (bool, integers of
// 8 to 64 bits, float32 or float64). Throws ValueError / TypeError.
HeldPoints points_from_numpy(py::handle xyz, py::handle attributes);

// (xyz as N x 3 float64, {name: N values}), owning the cloud's memory.
py::tuple points_to_numpy(PointCloud&& cloud);

}  // namespace sspc::python
