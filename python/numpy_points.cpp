#include "python/numpy_points.hpp"

#include <memory>
#include <string>
#include <utility>

namespace sspc::python {

namespace {

// The library's type for a numpy dtype, or none.
bool value_type_of(const py::dtype& dtype, ValueType& out) {
  const char kind = dtype.kind();
  const auto size = dtype.itemsize();
  if (kind == 'u' || kind == 'b') {
    if (size == 1) out = ValueType::U8;
    else if (size == 2) out = ValueType::U16;
    else if (size == 4) out = ValueType::U32;
    else if (size == 8) out = ValueType::U64;
    else return false;
    return true;
  }
  if (kind == 'i') {
    if (size == 1) out = ValueType::I8;
    else if (size == 2) out = ValueType::I16;
    else if (size == 4) out = ValueType::I32;
    else if (size == 8) out = ValueType::I64;
    else return false;
    return true;
  }
  if (kind == 'f' && (size == 4 || size == 8)) {
    out = size == 4 ? ValueType::F32 : ValueType::F64;
    return true;
  }
  return false;
}

const char* dtype_name(ValueType type) {
  switch (type) {
    case ValueType::U8: return "uint8";
    case ValueType::I8: return "int8";
    case ValueType::U16: return "uint16";
    case ValueType::I16: return "int16";
    case ValueType::U32: return "uint32";
    case ValueType::I32: return "int32";
    case ValueType::U64: return "uint64";
    case ValueType::I64: return "int64";
    case ValueType::F32: return "float32";
    case ValueType::F64: return "float64";
  }
  return "float64";
}

// numpy's contiguous native-order version of `a` in `type`: `a` itself
// when it already is one.
py::array contiguous(const py::array& a, const char* type) {
  return py::module_::import("numpy").attr("ascontiguousarray")(a, py::arg("dtype") = py::dtype(type));
}

// An array over `values`, which it keeps alive.
template <class Vector>
py::array owning_array(Vector&& values, const py::dtype& dtype, std::vector<py::ssize_t> shape) {
  if (values.empty()) return py::array(dtype, shape);
  auto* held = new Vector(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<Vector*>(p); });
  return py::array(dtype, std::move(shape), {}, held->data(), owner);
}

}  // namespace

HeldPoints points_from_numpy(py::handle xyz, py::handle attributes) {
  HeldPoints held;
  const py::array given = py::array::ensure(xyz);
  if (!given || given.ndim() != 2 || given.shape(1) != 3)
    throw py::value_error("xyz: expected an array of N x 3 coordinates");
  held.xyz = contiguous(given, "float64");
  held.view.xyz = static_cast<const double*>(held.xyz.data());
  held.view.count = static_cast<std::size_t>(held.xyz.shape(0));
  if (attributes.is_none()) return held;
  if (!py::isinstance<py::dict>(attributes)) throw py::type_error("attributes: expected a dict of name to array");
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(attributes)) {
    const std::string name = py::str(key);
    py::array a = py::array::ensure(value);
    ValueType type{};
    if (!a) throw py::type_error("attribute " + name + ": expected an array");
    if (!value_type_of(a.dtype(), type))
      throw py::type_error("attribute " + name + ": expected integers, booleans, float32 or float64");
    a = contiguous(a, dtype_name(type));
    if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != held.view.count)
      throw py::value_error("attribute " + name + ": expected " + std::to_string(held.view.count) +
                            " values, one per point");
    held.view.attributes.push_back({name, type, a.data()});
    held.attributes.push_back(std::move(a));
  }
  return held;
}

py::tuple points_to_numpy(PointCloud&& cloud) {
  const auto n = static_cast<py::ssize_t>(cloud.size());
  py::array xyz = owning_array(std::move(cloud.xyz), py::dtype("float64"), {n, 3});
  py::dict attributes;
  for (AttributeColumn& column : cloud.attributes)
    attributes[py::str(column.name)] = owning_array(std::move(column.values), py::dtype(dtype_name(column.type)), {n});
  return py::make_tuple(std::move(xyz), std::move(attributes));
}

}  // namespace sspc::python
