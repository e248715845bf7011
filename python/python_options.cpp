#include "python/python_options.hpp"

#include <pybind11/stl.h>

namespace sspc::python {

namespace {

// Reads the options of a dict one key at a time, and says which were not
// understood.
class OptionReader {
 public:
  explicit OptionReader(const py::dict& options) : options_(options) {}

  template <class T>
  void read(const char* key, T& into) {
    if (const py::object v = take(key); !v.is_none()) into = v.cast<T>();
  }
  py::object take(const char* key) {
    used_.append(key);
    return options_.contains(key) ? py::object(options_[key]) : py::object(py::none());
  }
  void check_all_used(const char* what) const {
    for (const auto& item : options_)
      if (!used_.contains(item.first))
        throw py::type_error(std::string(what) + ": unknown option " + std::string(py::str(item.first)));
  }

 private:
  const py::dict& options_;
  py::list used_;
};

// "all" (or None): every attribute; "none": none; else a name or a list.
std::optional<std::vector<std::string>> attribute_names(const py::object& v) {
  if (v.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s == "all") return std::nullopt;
    if (s == "none") return std::vector<std::string>{};
    return std::vector<std::string>{s};
  }
  return v.cast<std::vector<std::string>>();
}

}  // namespace

std::string path_string(py::handle path) {
  const py::module_ os = py::module_::import("os");
  const py::object p = os.attr("fsdecode")(os.attr("fspath")(path));
  return p.cast<std::string>();
}

Box box_from(py::handle six_numbers) {
  const auto v = six_numbers.cast<std::vector<double>>();
  if (v.size() != 6) throw py::value_error("bbox: expected six numbers x0, y0, z0, x1, y1, z1");
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

py::tuple box_to_python(const Box& b) {
  return py::make_tuple(b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]);
}

CompressSettings compress_settings(const py::dict& options) {
  CompressSettings s;
  OptionReader r(options);
  r.read("error", s.error);
  r.read("max_error", s.max_error);
  r.read("radius", s.radius);
  r.read("bins", s.bins);
  r.read("atoms", s.atoms);
  r.read("sparsity", s.sparsity);
  r.read("dictionary_bits", s.dictionary_bits);
  r.read("min_neighbors", s.min_neighbors);
  r.read("flat_radius", s.flat_radius);
  r.read("grow_dictionary", s.grow_dictionary);
  r.read("keep_points", s.keep_points);
  s.attributes = attribute_names(r.take("attributes"));
  r.read("attribute_steps", s.attribute_steps);
  if (const py::object crop = r.take("crop"); !crop.is_none()) s.crop = box_from(crop);
  r.read("threads", s.threads);
  r.read("memory_budget", s.memory_budget);
  r.read("tile_points", s.tile_points);
  if (const py::object t = r.take("temp_dir"); !t.is_none()) s.temp_dir = path_string(t);
  r.check_all_used("compress");
  return s;
}

DecodeRequest decode_request(const py::dict& options) {
  DecodeRequest d;
  OptionReader r(options);
  if (const py::object box = r.take("bbox"); !box.is_none()) d.box = box_from(box);
  r.read("tiles", d.tiles);
  d.attributes = attribute_names(r.take("attributes"));
  r.read("skip_corrupt", d.skip_corrupt);
  r.read("spacing", d.spacing);
  r.read("points_per_unit_area", d.points_per_unit_area);
  r.read("threads", d.threads);
  r.check_all_used("decompress");
  return d;
}

py::dict summary_to_python(const CompressSummary& s) {
  py::dict d;
  d["points_in"] = s.points_in;
  d["bytes"] = s.bytes;
  d["tiles"] = s.tiles;
  d["seeds"] = s.seeds;
  d["direct_points"] = s.direct_points;
  d["dropped_non_finite"] = s.dropped_non_finite;
  d["radius"] = s.radius;
  d["target_error"] = s.target_error;
  d["attributes"] = s.attributes;
  d["dropped_fields"] = s.dropped_fields;
  d["seconds"] = s.seconds;
  return d;
}

py::dict summary_to_python(const DecodeSummary& s) {
  py::dict d;
  d["points"] = s.points;
  d["tiles"] = s.tiles;
  d["tiles_in_file"] = s.tiles_in_file;
  d["bytes_read"] = s.bytes_read;
  d["skipped_tiles"] = s.skipped_tiles;
  d["seconds"] = s.seconds;
  return d;
}

py::dict info_to_python(const ContainerInfo& info) {
  py::dict d;
  d["version"] = info.version;
  d["file_bytes"] = info.file_bytes;
  d["input_points"] = info.input_points;
  d["bbox"] = box_to_python(info.bbox);
  d["tiles"] = info.tiles;
  d["radius"] = info.radius;
  d["target_error"] = info.target_error;
  d["input_spacing"] = info.input_spacing ? py::object(py::float_(*info.input_spacing)) : py::object(py::none());
  d["max_error"] = info.max_error ? py::object(py::float_(*info.max_error)) : py::object(py::none());
  d["keep_points"] = info.keep_points;
  py::list attributes;
  for (const AttributeInfo& a : info.attributes) {
    py::dict ad;
    ad["name"] = a.name;
    ad["type"] = value_type_name(a.type);
    ad["kind"] = a.continuous ? "continuous" : "categorical";
    ad["step"] = a.step;
    attributes.append(std::move(ad));
  }
  d["attributes"] = std::move(attributes);
  return d;
}

}  // namespace sspc::python
