#pragma once
// Python values to the library's settings and back: option dicts (the
// keyword arguments python/sspc/__init__.py collects), boxes as six
// numbers x0, y0, z0, x1, y1, z1 (as the command line's --bbox), summaries
// as dicts.
#include <string>

#include <pybind11/pybind11.h>

#include "sspc/compress.hpp"
#include "sspc/container.hpp"
#include "sspc/decompress.hpp"

namespace sspc::python {

namespace py = pybind11;

// A str, bytes or os.PathLike as a file name.
std::string path_string(py::handle path);

Box box_from(py::handle six_numbers);
py::tuple box_to_python(const Box& box);

// Keys are CompressSettings' and DecodeRequest's member names; None
// leaves a setting at its default. Unknown keys raise TypeError. The
// progress callback is set by the caller.
CompressSettings compress_settings(const py::dict& options);
DecodeRequest decode_request(const py::dict& options);

py::dict summary_to_python(const CompressSummary& s);
py::dict summary_to_python(const DecodeSummary& s);
py::dict info_to_python(const ContainerInfo& info);

}  // namespace sspc::python
