// sspc._core: the library's calls for Python. Each runs its job on a thread
// of its own without the GIL, while the calling thread waits and watches
// for signals (only it sees them); the progress callback takes the GIL for
// each call. A KeyboardInterrupt, or any exception the callback raises,
// stops the job the way a callback returning False does, then is raised in
// the caller.
#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "python/numpy_points.hpp"
#include "python/python_options.hpp"
#include "sspc/sspc.hpp"

namespace sspc::python {

namespace {

// How often a waiting caller looks for a signal.
constexpr std::chrono::milliseconds kSignalPoll{50};

// Python's side of a job: the user's progress function (or none), and the
// Python exception that stopped the job, raised once the job is over.
class JobRunner {
 public:
  explicit JobRunner(py::object progress) : progress_(std::move(progress)) {}
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  // Always set, so that a signal stops the job at its next event.
  ProgressCallback callback() {
    return [this](const Progress& p) { return call(p); };
  }

  // Runs `job` on its own thread; raises the Python exception that stopped
  // it instead of sspc::Cancelled when there was one. Called with the GIL.
  template <class Job>
  auto run(Job&& job) -> decltype(job()) {
    std::packaged_task<decltype(job())()> task(std::forward<Job>(job));
    auto result = task.get_future();
    {
      py::gil_scoped_release release;
      std::thread worker(std::move(task));
      while (result.wait_for(kSignalPoll) != std::future_status::ready) {
        py::gil_scoped_acquire gil;
        if (!stop_ && PyErr_CheckSignals() != 0) stop_with(py::error_already_set());
      }
      worker.join();
    }
    if (!stop_ && PyErr_CheckSignals() != 0) stop_with(py::error_already_set());
    try {
      auto value = result.get();
      if (failure_) throw *failure_;  // a signal after the job's last event
      return value;
    } catch (const Cancelled&) {
      if (failure_) throw *failure_;
      throw;
    }
  }

 private:
  bool call(const Progress& p) {
    if (stop_) return false;
    if (progress_.is_none()) return true;
    py::gil_scoped_acquire gil;
    try {
      const py::object answer = progress_(p);
      // Only False stops: a callback that returns nothing carries on.
      return !(py::isinstance<py::bool_>(answer) && !answer.cast<bool>());
    } catch (py::error_already_set& e) {
      stop_with(std::move(e));
      return false;
    }
  }

  // The first Python error (taken with the GIL held) is the job's outcome.
  void stop_with(py::error_already_set&& e) {
    if (!failure_) failure_.emplace(std::move(e));
    stop_ = true;
  }

  py::object progress_;
  std::optional<py::error_already_set> failure_;  // written with the GIL held
  std::atomic<bool> stop_{false};
};

py::bytes to_bytes(const std::vector<std::uint8_t>& v) {
  return py::bytes(reinterpret_cast<const char*>(v.data()), v.size());
}

py::object compress_points(py::handle xyz, py::handle attributes, const py::dict& options, py::handle output,
                           py::object progress) {
  const HeldPoints points = points_from_numpy(xyz, attributes);
  CompressSettings settings = compress_settings(options);
  JobRunner runner(std::move(progress));
  settings.progress = runner.callback();
  if (!output.is_none()) {
    const std::string path = path_string(output);
    return summary_to_python(runner.run([&] { return compress(points.view, path, settings); }));
  }
  CompressSummary summary;
  const std::vector<std::uint8_t> bytes = runner.run([&] { return compress(points.view, settings, &summary); });
  return to_bytes(bytes);
}

py::dict compress_files(py::handle inputs, py::handle output, const py::dict& options, py::object progress) {
  std::vector<std::string> paths;
  if (py::isinstance<py::str>(inputs) || py::isinstance<py::bytes>(inputs) || py::hasattr(inputs, "__fspath__")) {
    paths.push_back(path_string(inputs));
  } else {
    for (const py::handle in : inputs) paths.push_back(path_string(in));
  }
  const std::string out = path_string(output);
  CompressSettings settings = compress_settings(options);
  JobRunner runner(std::move(progress));
  settings.progress = runner.callback();
  return summary_to_python(runner.run([&] { return compress_file(paths, out, settings); }));
}

py::tuple decompress_points(py::handle source, const py::dict& options, py::object progress) {
  DecodeRequest request = decode_request(options);
  JobRunner runner(std::move(progress));
  request.progress = runner.callback();
  PointCloud cloud;
  if (PyObject_CheckBuffer(source.ptr()) && !py::isinstance<py::str>(source)) {
    const py::buffer_info bytes = py::reinterpret_borrow<py::buffer>(source).request();
    const std::span<const std::uint8_t> view(static_cast<const std::uint8_t*>(bytes.ptr),
                                             static_cast<std::size_t>(bytes.size * bytes.itemsize));
    cloud = runner.run([&] { return decompress(view, request); });
  } else {
    const std::string path = path_string(source);
    cloud = runner.run([&] { return decompress(path, request); });
  }
  return points_to_numpy(std::move(cloud));
}

py::dict decompress_to_file(py::handle input, py::handle output, const py::dict& options, py::object progress) {
  const std::string in = path_string(input), out = path_string(output);
  DecodeRequest request = decode_request(options);
  JobRunner runner(std::move(progress));
  request.progress = runner.callback();
  return summary_to_python(runner.run([&] { return decompress_file(in, out, request); }));
}

py::tuple container_decode(const Container& c, const py::dict& options, py::object progress) {
  DecodeRequest request = decode_request(options);
  JobRunner runner(std::move(progress));
  request.progress = runner.callback();
  return points_to_numpy(runner.run([&] { return c.decode(request); }));
}

// The ErrorCode as spelled in C++, for Python code to compare with.
const char* code_identifier(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "InvalidArgument";
    case ErrorCode::Io: return "Io";
    case ErrorCode::Truncated: return "Truncated";
    case ErrorCode::Corrupted: return "Corrupted";
    case ErrorCode::ChecksumMismatch: return "ChecksumMismatch";
    case ErrorCode::VersionUnsupported: return "VersionUnsupported";
    case ErrorCode::LimitExceeded: return "LimitExceeded";
    case ErrorCode::Internal: return "Internal";
  }
  return "Internal";
}

// sspc.Error(message) with .code, the ErrorCode's name ("Corrupted", ...).
// The types are never freed: a static destructor would run after the
// interpreter has gone.
void register_errors(py::module_& m) {
  static const auto* error = new py::exception<Error>(m, "Error", PyExc_RuntimeError);
  static const auto* cancelled = new py::exception<Cancelled>(m, "Cancelled", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const py::object instance = py::handle(error->ptr())(e.what());
      instance.attr("code") = code_identifier(e.code());
      PyErr_SetObject(error->ptr(), instance.ptr());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled->ptr(), e.what());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "sspc's compiled half; use the package sspc";
  m.attr("__version__") = version();
  register_errors(m);

  py::class_<Progress>(m, "Progress", "How far a job has gone (passed to progress callbacks)")
      .def_readonly("stage", &Progress::stage)
      .def_readonly("tiles_done", &Progress::tiles_done)
      .def_readonly("tiles_total", &Progress::tiles_total)
      .def_readonly("points_done", &Progress::points_done)
      .def_readonly("points_total", &Progress::points_total)
      .def("__repr__", [](const Progress& p) {
        return "Progress(" + p.stage + ", tiles " + std::to_string(p.tiles_done) + "/" +
               std::to_string(p.tiles_total) + ")";
      });

  py::class_<TileInfo>(m, "Tile", "One tile of a container, as its index lists it")
      .def_readonly("index", &TileInfo::index)
      .def_property_readonly("bbox", [](const TileInfo& t) { return box_to_python(t.box); })
      .def_readonly("points", &TileInfo::points)
      .def_readonly("seeds", &TileInfo::seeds)
      .def_readonly("direct_points", &TileInfo::direct_points)
      .def_readonly("bytes", &TileInfo::bytes)
      .def("__repr__", [](const TileInfo& t) {
        return "Tile(" + std::to_string(t.index) + ", " + std::to_string(t.points) + " points)";
      });

  py::class_<Container>(m, "Container")
      .def(py::init([](py::handle path) { return Container(path_string(path)); }), py::arg("path"))
      .def_property_readonly("path", &Container::path)
      .def_property_readonly("info", [](const Container& c) { return info_to_python(c.info()); })
      .def_property_readonly("tiles", &Container::tiles)
      .def("_decode", &container_decode, py::arg("options"), py::arg("progress") = py::none());

  m.def("tune_process_allocator", &tune_process_allocator,
        "Sets the C library's allocator as the sspc command line does (one arena, large blocks kept in the "
        "heap, huge pages): permanent and process-wide, for a script whose main work is sspc jobs; call it "
        "first. About a tenth of a compression's time goes to page faults without it.");
  m.def("_compress", &compress_points, py::arg("xyz"), py::arg("attributes"), py::arg("options"),
        py::arg("output"), py::arg("progress"));
  m.def("_compress_file", &compress_files, py::arg("inputs"), py::arg("output"), py::arg("options"),
        py::arg("progress"));
  m.def("_decompress", &decompress_points, py::arg("source"), py::arg("options"), py::arg("progress"));
  m.def("_decompress_file", &decompress_to_file, py::arg("input"), py::arg("output"), py::arg("options"),
        py::arg("progress"));
}

}  // namespace sspc::python
