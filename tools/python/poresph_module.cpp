// The `poresph` Python module: a thin layer over the libraries, as the CLIs are. An image array
// takes mkmedium --image's path (mkmedium::buildColumn, makeColumnMedium) and the analysis
// sphdiff's (prepareAnalysis, poresph::analyse, buildReport), so the result is report.json's.
//
//   import numpy, poresph
//   pore = numpy.ones((40, 40, 60), dtype=bool)
//   r = poresph.tortuosity(pore, dx=1e-5)          # steady tau, report.json's keys
//   print(r["tau"], r["porosity_open"])
//
// It changes no process-wide state: threads are an argument of each call (OpenMP's num_threads
// clause, never omp_set_num_threads), and the GIL is released while C++ works. Ctrl-C stops a
// tortuosity() call between time-step batches or CG iterations (interruptibly).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>

#include "options.hpp"           // mkmedium's Options, buildColumn, makeColumnMedium
#include "outputs.hpp"           // sphdiff's buildReport
#include "prepare_analysis.hpp"  // sphdiff's prepareAnalysis
#include "poresph/analysis.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/version.hpp"

namespace py = pybind11;
using nlohmann::json;
namespace g = poresph::geom;

namespace {

/// A medium and where it came from (a file, or the call that made it): the report's medium path.
struct PyMedium {
  poresph::Medium medium;
  std::string source;
};

py::object toPython(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

template <typename T>
json orNull(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

/// The pore-rule arguments as given, for the provenance.
json ruleArguments(const std::optional<double>& pore_value, const std::optional<double>& threshold, bool pore_below,
                   bool pore_above) {
  return {{"pore_value", orNull(pore_value)}, {"threshold", orNull(threshold)}, {"pore_below", pore_below},
          {"pore_above", pore_above}};
}

json toJson(const py::handle& o) { return json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>()); }

/// fn() on a worker thread with the GIL released, while this thread (holding the GIL between
/// waits) runs Python's signal handlers every 50 ms: on Ctrl-C (KeyboardInterrupt, or any handler
/// that raises) it sets `cancel`, which fn's solvers check between time-step batches and CG
/// iterations (poresph::Cancelled), waits for the worker and raises the handler's exception.
/// Python runs signal handlers on its main thread only: called from another thread, fn runs to
/// its end. fn must not touch Python objects.
template <class Fn>
auto interruptibly(std::atomic<bool>& cancel, Fn&& fn) -> decltype(fn()) {
  std::optional<decltype(fn())> result;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(fn());
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        interrupted = PyErr_CheckSignals() != 0;  // the handler's exception stays set
      }
      if (interrupted) cancel = true;
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

/// A UserWarning (an exception where the warnings filter makes it one).
void warn(const std::string& message) {
  if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) < 0) throw py::error_already_set();
}

/// A read-only NumPy view of memory owned by `owner` (kept alive by the view): no copy.
template <typename T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// What an array argument was, for the provenance (its samples are not recorded).
json describeArray(const py::array& a) {
  json shape = json::array();
  for (py::ssize_t k = 0; k < a.ndim(); ++k) shape.push_back(a.shape(k));
  const int flags = a.flags();
  const char* order = flags & py::array::c_style ? "C" : flags & py::array::f_style ? "F" : "strided";
  return {{"shape", shape}, {"dtype", py::str(a.dtype()).cast<std::string>()}, {"order", order}};
}

mkmedium::Periodic periodicFrom(const std::string& p) {
  if (p == "none") return mkmedium::Periodic::None;
  if (p == "lateral") return mkmedium::Periodic::Lateral;
  if (p == "all") return mkmedium::Periodic::All;
  throw std::invalid_argument("periodic: '" + p + "' is not one of 'none', 'lateral', 'all'");
}

/// axis=None (the image's last), 0..2 or "x", "y", "z".
int axisFrom(const py::object& axis) {
  if (axis.is_none()) return -1;
  if (py::isinstance<py::str>(axis)) {
    const std::string a = axis.cast<std::string>();
    if (a == "x" || a == "y" || a == "z") return a[0] - 'x';
    throw std::invalid_argument("axis: '" + a + "' is not x, y or z");
  }
  if (py::isinstance<py::int_>(axis) && !py::isinstance<py::bool_>(axis)) {
    const long a = axis.cast<long>();
    if (a >= 0 && a <= 2) return int(a);
  }
  throw std::invalid_argument("axis: must be None, 0, 1, 2 or 'x', 'y', 'z', got " + py::repr(axis).cast<std::string>());
}

void requirePositive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0))
    throw std::invalid_argument(std::string(name) + ": must be a positive finite number, got " + std::to_string(v));
}

/// mkmedium's pore-rule options, spelled as keyword arguments.
/// `image`: the array, whose dtype says whether a rule is needed; nullptr for a file (its reader says).
g::PoreRule ruleFrom(const py::array* image, const std::optional<double>& pore_value,
                     const std::optional<double>& threshold, bool pore_below, bool pore_above) {
  g::PoreRule rule;
  if (pore_value && threshold) throw std::invalid_argument("pore_value and threshold: give one of them");
  if (threshold && pore_below == pore_above)
    throw std::invalid_argument("threshold: say which side is pore with pore_below=True or pore_above=True");
  if (!threshold && (pore_below || pore_above)) throw std::invalid_argument("pore_below/pore_above: need threshold");
  if (pore_value) rule.value = *pore_value;
  if (threshold) rule.threshold = *threshold, rule.below = pore_below;
  if (image && !pore_value && !threshold && image->dtype().kind() != 'b')
    throw std::invalid_argument("pore_value: a non-boolean image (dtype " + py::str(image->dtype()).cast<std::string>() +
                                ") needs pore_value= or threshold= to say which voxels are pore");
  return rule;
}

/// The array's samples read in place through its strides (C, Fortran or any view); refused
/// (std::invalid_argument, "image: ...") as a file would be: NaN, no pore voxel, bad dtype or shape.
g::PoreImage poreImageFrom(const py::array& a, const g::PoreRule& rule) {
  g::SampleType type;
  type.kind = a.dtype().kind();
  type.bytes = int(a.itemsize());
  type.big_endian = a.dtype().attr("byteorder").cast<std::string>() == ">";
  std::vector<long> shape, strides;
  for (py::ssize_t k = 0; k < a.ndim(); ++k) shape.push_back(long(a.shape(k))), strides.push_back(long(a.strides(k)));
  g::PoreImage im;
  {
    py::gil_scoped_release release;
    im = g::poreImage(a.data(), type, shape, strides, rule, "image");
  }
  return im;
}

/// Options every generator shares; `generator` names the call in the medium's provenance.
PyMedium build(mkmedium::Options& o, std::optional<g::PoreImage> image, const std::string& generator,
               const json& arguments) {
  o.quiet = true;
  mkmedium::ColumnMedium c;
  {
    py::gil_scoped_release release;
    mkmedium::Built b = mkmedium::buildColumn(o, std::move(image));
    b.params["python"] = {{"function", generator}, {"arguments", arguments}};
    c = mkmedium::makeColumnMedium(o, b, generator);
    py::gil_scoped_acquire acquire;
    for (const std::string& w : b.warnings) warn(w);
  }
  if (!c.fill.spans) warn(generator + ": no pore path joins inlet and outlet (tau is infinite)");
  std::ostringstream call;
  call << generator << "(" << arguments.dump() << ")";
  return PyMedium{std::move(c.medium), call.str()};
}

/// What medium_from_image and tortuosity take besides the array or file: the file's layout
/// (raw_*), and the crop and coarsening any image takes, as mkmedium's --crop, --coarsen, ...
struct ImageKeywords {
  py::object crop, coarsen, raw_dims, raw_type, raw_endian;
  bool any() const { return !crop.is_none() || !coarsen.is_none() || !raw_dims.is_none() || !raw_type.is_none() || !raw_endian.is_none(); }
};

/// mkmedium's comma list from a string as the CLI takes it, or from a sequence whose items
/// `item` spells (a (start, end) pair as "start:end", a count as itself); "" for None.
template <class Item>
std::string listText(const py::object& v, const std::string& usage, Item&& item) {
  if (v.is_none()) return "";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  std::string text;
  try {
    for (const py::handle x : v) text += (text.empty() ? "" : ",") + item(x);
  } catch (const std::exception&) {  // not iterable, or an item of the wrong kind
    throw std::invalid_argument(usage);
  }
  return text;
}

mkmedium::ImageFileText imageText(const ImageKeywords& k) {
  mkmedium::ImageFileText t;
  t.crop = listText(k.crop, "crop: give 'X0:X1,Y0:Y1[,Z0:Z1]' or ((x0, x1), (y0, y1)[, (z0, z1)]) in voxels",
                    [](py::handle r) {
                      const auto [a, b] = r.cast<std::pair<long, long>>();
                      return std::to_string(a) + ":" + std::to_string(b);
                    });
  t.raw_dims = listText(k.raw_dims, "raw_dims: give 'X,Y[,Z]' or (X, Y[, Z]) voxels",
                        [](py::handle n) { return std::to_string(n.cast<long>()); });
  if (!k.coarsen.is_none()) t.coarsen = py::str(k.coarsen).cast<std::string>();
  if (!k.raw_type.is_none()) t.raw_type = k.raw_type.cast<std::string>();
  if (!k.raw_endian.is_none()) t.raw_endian = k.raw_endian.cast<std::string>();
  return t;
}

json imageKeywordsJson(const ImageKeywords& k) {
  return {{"crop", toJson(k.crop)}, {"coarsen", toJson(k.coarsen)}, {"raw_dims", toJson(k.raw_dims)},
          {"raw_type", toJson(k.raw_type)}, {"raw_endian", toJson(k.raw_endian)}};
}

/// A path (str or os.PathLike) as a string, or nullopt for anything else.
std::optional<std::string> pathOf(const py::object& image) {
  if (!py::isinstance<py::str>(image) && !py::hasattr(image, "__fspath__")) return std::nullopt;
  return py::module_::import("os").attr("fspath")(image).cast<std::string>();
}

/// mkmedium --image of an array or of an image file (TIFF, a directory or glob of slices, .npy,
/// raw with raw_dims); `dx` may be None for a TIFF whose tags (or ImageJ calibration) state it.
PyMedium mediumFromImage(const py::object& image, const std::optional<double>& dx, const py::object& axis,
                         const std::optional<double>& pore_value, const std::optional<double>& threshold,
                         bool pore_below, bool pore_above, const std::string& periodic, double h_factor,
                         bool keep_closed, const ImageKeywords& keywords) {
  auto python_name = [](const std::string& option) {
    std::string n = option;
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  };
  const mkmedium::ImageFileText text = imageText(keywords);
  mkmedium::Options o;
  o.mode = mkmedium::Mode::Image;
  std::optional<py::array> array;
  json described;
  if (const std::optional<std::string> path = pathOf(image)) {
    o.image = mkmedium::imageFileOptions(*path, text, python_name);
    if (o.image.format != "raw" && (!keywords.raw_type.is_none() || !keywords.raw_endian.is_none()))
      throw std::invalid_argument("raw_type/raw_endian: apply to a raw image file (with raw_dims) only");
    described = {{"path", *path}, {"format", o.image.format}};
  } else {
    array = py::array::ensure(image);
    if (!*array) throw std::invalid_argument("image: not an array, a path or a poresph.Medium");
    if (!keywords.raw_dims.is_none() || !keywords.raw_type.is_none() || !keywords.raw_endian.is_none())
      throw std::invalid_argument("raw_dims: applies to a raw image file; an array has its own shape and dtype");
    o.image.path = "<numpy array>";
    o.image.format = "array";
    mkmedium::cropAndCoarsening(text, python_name, o.image);
    described = describeArray(*array);
  }
  if (dx) requirePositive(*dx, "dx");
  else if (array) throw std::invalid_argument("dx: give the voxel size in metres (an array carries none)");
  o.dx = dx.value_or(0.0);
  o.image.rule = ruleFrom(array ? &*array : nullptr, pore_value, threshold, pore_below, pore_above);
  o.image.axis = axisFrom(axis);
  o.periodic = periodicFrom(periodic);
  o.h_factor = h_factor;
  o.keep_closed = keep_closed;
  json arguments = ruleArguments(pore_value, threshold, pore_below, pore_above);
  arguments.update({{"image", described},
                    {"dx", orNull(dx)},
                    {"axis", o.image.axis < 0 ? json(nullptr) : json(std::string(1, "xyz"[o.image.axis]))},
                    {"periodic", periodic},
                    {"h_factor", h_factor},
                    {"keep_closed", keep_closed}});
  arguments.update(imageKeywordsJson(keywords));
  std::optional<g::PoreImage> pores;
  if (array) pores = poreImageFrom(*array, o.image.rule);
  return build(o, std::move(pores), "poresph.medium_from_image", arguments);
}

g::LengthRange rangeFrom(const std::pair<double, double>& r, const char* name) {
  if (!(r.first > 0.0 && r.first <= r.second))
    throw std::invalid_argument(std::string(name) + ": give (min, max) with 0 < min <= max, in metres");
  return {r.first, r.second};
}

void sizeAndDx(mkmedium::Options& o, const std::optional<std::vector<double>>& size, const std::optional<double>& dx) {
  if (size) o.size = *size;
  if (dx) {
    requirePositive(*dx, "dx");
    o.dx = *dx;
  }
}

/// "random" or degrees.
void angleFrom(const py::object& v, const char* name, double& deg, bool& random) {
  random = py::isinstance<py::str>(v) && v.cast<std::string>() == "random";
  if (random) return;
  if (py::isinstance<py::str>(v)) throw std::invalid_argument(std::string(name) + ": give degrees or 'random'");
  deg = v.cast<double>();
}

json angleJson(const py::object& v) { return py::isinstance<py::str>(v) ? json(v.cast<std::string>()) : json(v.cast<double>()); }

PyMedium plates(const std::optional<std::vector<double>>& size, const std::optional<double>& dx,
                const std::optional<double>& porosity, long count, double angle, const py::object& azimuth,
                const py::object& spin, const std::pair<double, double>& plate_length,
                const std::pair<double, double>& plate_width, const std::pair<double, double>& plate_thickness,
                const std::string& centres, const std::string& periodic, std::uint64_t seed, double h_factor,
                bool keep_closed, bool subvoxel) {
  mkmedium::Options o;
  o.mode = mkmedium::Mode::Plates;
  o.subvoxel = subvoxel;
  sizeAndDx(o, size, dx);
  o.porosity = porosity;
  o.plates.count = count;
  o.plates.angle_deg = angle;
  angleFrom(azimuth, "azimuth", o.plates.azimuth_deg, o.plates.random_azimuth);
  angleFrom(spin, "spin", o.plates.spin_deg, o.plates.random_spin);
  o.plates.length = rangeFrom(plate_length, "plate_length");
  o.plates.width = rangeFrom(plate_width, "plate_width");
  o.plates.thickness = rangeFrom(plate_thickness, "plate_thickness");
  if (centres != "dilated" && centres != "column") throw std::invalid_argument("centres: must be 'dilated' or 'column'");
  o.plates.centres = centres == "dilated" ? g::CentreRegion::Dilated : g::CentreRegion::Column;
  o.periodic = periodicFrom(periodic);
  o.seed = seed;
  o.h_factor = h_factor;
  o.keep_closed = keep_closed;
  const json arguments = {{"size", orNull(size)}, {"dx", orNull(dx)},
                          {"porosity", orNull(porosity)}, {"count", count},
                          {"angle", angle}, {"azimuth", angleJson(azimuth)}, {"spin", angleJson(spin)},
                          {"plate_length", plate_length}, {"plate_width", plate_width},
                          {"plate_thickness", plate_thickness}, {"centres", centres}, {"periodic", periodic},
                          {"seed", seed}, {"h_factor", h_factor}, {"keep_closed", keep_closed}, {"subvoxel", subvoxel}};
  return build(o, std::nullopt, "poresph.plates", arguments);
}

PyMedium spheres(const std::optional<std::vector<double>>& size, const std::optional<double>& dx,
                 const std::optional<double>& porosity, const std::optional<int>& sphere_count,
                 const std::pair<double, double>& diameter, const std::string& distribution, double friction,
                 double restitution, const std::string& periodic, std::uint64_t seed, double h_factor,
                 bool keep_closed, bool subvoxel) {
  mkmedium::Options o;
  o.mode = mkmedium::Mode::Spheres;
  o.subvoxel = subvoxel;
  sizeAndDx(o, size, dx);
  o.porosity = porosity;
  o.auto_sphere_count = !sphere_count;
  if (sphere_count) o.pack.count = *sphere_count;
  const g::LengthRange d = rangeFrom(diameter, "diameter");
  o.pack.d_min = d.min;
  o.pack.d_max = d.max;
  o.pack.distribution = distribution;
  o.pack.friction = friction;
  o.pack.restitution = restitution;
  o.periodic = periodicFrom(periodic);
  if (o.periodic == mkmedium::Periodic::All)
    throw std::invalid_argument("periodic: 'all' is not available for spheres (the DEM column has a floor and a plate)");
  o.seed = seed;
  o.h_factor = h_factor;
  o.keep_closed = keep_closed;
  const json arguments = {{"size", orNull(size)}, {"dx", orNull(dx)},
                          {"porosity", orNull(porosity)},
                          {"sphere_count", orNull(sphere_count)},
                          {"diameter", diameter}, {"distribution", distribution}, {"friction", friction},
                          {"restitution", restitution}, {"periodic", periodic}, {"seed", seed},
                          {"h_factor", h_factor}, {"keep_closed", keep_closed}, {"subvoxel", subvoxel}};
  return build(o, std::nullopt, "poresph.spheres", arguments);
}

PyMedium inlineArray(int dim, const std::optional<std::vector<double>>& size, const std::optional<double>& dx,
                     const std::optional<double>& radius, const std::optional<double>& porosity, double pitch,
                     const std::string& periodic, double h_factor, bool keep_closed, bool subvoxel) {
  mkmedium::Options o;
  o.mode = mkmedium::Mode::Inline;
  o.subvoxel = subvoxel;
  o.dim = dim;
  sizeAndDx(o, size, dx);
  o.radius = radius;
  o.porosity = porosity;
  requirePositive(pitch, "pitch");
  o.pitch = pitch;
  o.periodic = periodicFrom(periodic);
  o.h_factor = h_factor;
  o.keep_closed = keep_closed;
  const json arguments = {{"dim", dim}, {"size", orNull(size)},
                          {"dx", orNull(dx)}, {"radius", orNull(radius)},
                          {"porosity", orNull(porosity)}, {"pitch", pitch},
                          {"periodic", periodic}, {"h_factor", h_factor}, {"keep_closed", keep_closed},
                          {"subvoxel", subvoxel}};
  return build(o, std::nullopt, "poresph.inline", arguments);
}

/// sphdiff's analysis of `pm` and its report; `arguments` are the call's, for the provenance.
py::object analyseMedium(const PyMedium& pm, const std::string& method, double De, double h_factor,
                         const std::string& lateral, const std::string& integrator,
                         const std::optional<std::vector<double>>& tv, int threads, const json& arguments) {
  namespace sd = poresph::sphdiff;
  sd::Options o;
  o.medium = pm.source;
  o.quiet = true;
  o.command_line = "poresph.tortuosity(" + arguments.dump() + ")";
  poresph::AnalysisSettings& s = o.analysis;
  if (method == "steady") {
    s.transient_estimate = false;
  } else if (method == "tensor") {
    s.transient_estimate = false;
    s.tensor = true;
    const poresph::ParticleSet& p = pm.medium.particles;
    for (int a = 0; a < p.dim; ++a)
      if (!p.periodic[std::size_t(a)])
        throw std::invalid_argument(std::string("method: 'tensor' needs a medium periodic along every axis "
                                                "(periodic='all'); this one is not periodic along ") +
                                    "xyz"[a]);
  } else if (method != "transient") {
    throw std::invalid_argument("method: '" + method + "' is not one of 'steady', 'transient', 'tensor'");
  }
  if (tv && method != "transient") throw std::invalid_argument("tv: output times are for method='transient'");
  if (integrator != "heun" && method != "transient")
    throw std::invalid_argument("integrator: applies to method='transient'");
  if (lateral != "" && lateral != "walls" && lateral != "periodic" && lateral != "mirror")
    throw std::invalid_argument("lateral: '" + lateral + "' is not one of None, 'walls', 'periodic', 'mirror'");
  if (threads < 0) throw std::invalid_argument("threads: must be >= 0 (0: all cores)");
  o.lateral = lateral;
  s.transient.D_e = De;
  s.transient.h_factor = h_factor;
  s.transient.threads = threads;
  if (integrator != "heun" && integrator != "bdf2" && integrator != "cn")
    throw std::invalid_argument("integrator: '" + integrator + "' is not 'heun', 'bdf2' or 'cn'");
  s.transient.integrator = integrator == "bdf2" ? poresph::Integrator::BDF2
                           : integrator == "cn" ? poresph::Integrator::CrankNicolson
                                                : poresph::Integrator::Heun;
  s.transient.output_tv = tv ? *tv : poresph::tvRange(0.02, 0.6, 0.02);
  std::atomic<bool> cancel{false};
  s.transient.cancel = &cancel;  // Ctrl-C stops the run (interruptibly)
  json report = interruptibly(cancel, [&] {
    sd::prepareAnalysis(o, pm.medium);
    const poresph::AnalysisResult r = poresph::analyse(pm.medium.particles, s);
    return sd::buildReport(o, pm.medium, r, sd::OutputPaths{});
  });
  report["outputs"] = {{"series_csv", nullptr}, {"profiles_csv", nullptr}, {"snapshots", json::array()}};
  report["engine"] = {{"name", "builtin"}, {"ranks", 1}};  // sphdiff's default --engine; PETSc is not offered here
  report["python"] = {{"function", "poresph.tortuosity"}, {"arguments", arguments}};
  if (!report["connected"].get<bool>()) warn("poresph.tortuosity: no open path from inlet to outlet: tau is infinite (None)");
  return toPython(report);
}

py::object tortuosity(const py::object& image, const std::optional<double>& dx, const py::object& axis,
                      const std::string& method, const std::optional<double>& pore_value,
                      const std::optional<double>& threshold, bool pore_below, bool pore_above,
                      const std::string& periodic, double h_factor, double De, const std::optional<std::string>& lateral,
                      const std::string& integrator, const std::optional<std::vector<double>>& tv, int threads,
                      const ImageKeywords& keywords) {
  json arguments = ruleArguments(pore_value, threshold, pore_below, pore_above);
  arguments.update({{"dx", orNull(dx)},
                    {"axis", axis.is_none() ? json(nullptr) : toJson(axis)},
                    {"method", method},
                    {"periodic", periodic},
                    {"h_factor", h_factor},
                    {"De", De},
                    {"lateral", orNull(lateral)},
                    {"integrator", integrator},
                    {"tv", orNull(tv)},
                    {"threads", threads}});
  if (py::isinstance<PyMedium>(image)) {
    if (dx || !axis.is_none() || pore_value || threshold || pore_below || pore_above || periodic != "none" || keywords.any())
      throw std::invalid_argument("dx: a Medium carries its own dx, axis, pore space and periodicity; "
                                  "give those arguments with an image only");
    const PyMedium& pm = image.cast<const PyMedium&>();
    arguments["image"] = {{"medium", pm.source}};
    return analyseMedium(pm, method, De, h_factor, lateral.value_or(""), integrator, tv, threads, arguments);
  }
  const PyMedium pm = mediumFromImage(image, dx, axis, pore_value, threshold, pore_below, pore_above, periodic, h_factor,
                                      false, keywords);
  arguments["image"] = json::parse(pm.medium.info.generator_params).at("python").at("arguments").at("image");
  arguments.update(imageKeywordsJson(keywords));
  return analyseMedium(pm, method, De, h_factor, lateral.value_or(""), integrator, tv, threads, arguments);
}

py::dict infoDict(const poresph::MediumInfo& i) {
  py::dict d;
  d["schema_version"] = i.schema_version;
  d["porosity"] = i.porosity;
  d["porosity_open"] = i.porosity_open;
  d["closed_pore_fraction"] = i.closed_pore_fraction;
  d["closed_pore_count"] = i.closed_pore_count;
  d["flood_filled"] = i.flood_filled;
  d["generator"] = i.generator;
  d["generator_version"] = i.generator_version;
  d["seed"] = i.seed;
  try {
    d["generator_params"] = toPython(json::parse(i.generator_params));
  } catch (const json::exception&) {
    d["generator_params"] = i.generator_params;  // not JSON: kept verbatim, as sphdiff's report does
  }
  return d;
}

/// A read-only view of one per-particle array of doubles of the medium behind `self`.
py::array particleDoubles(const py::object& self, std::vector<double> poresph::ParticleSet::*field) {
  const std::vector<double>& v = self.cast<const PyMedium&>().medium.particles.*field;
  return view(v.data(), {py::ssize_t(v.size())}, {py::ssize_t(sizeof(double))}, self);
}

/// The solid mask as shape (nx, ny[, nz]) indexed [x, y, z] over its storage (x fastest).
py::array solidView(const py::object& self) {
  const poresph::SolidMask& s = self.cast<const PyMedium&>().medium.solid;
  const int dim = self.cast<const PyMedium&>().medium.particles.dim;
  std::vector<py::ssize_t> shape{s.dims[0], s.dims[1]}, strides{1, s.dims[0]};
  if (dim == 3) shape.push_back(s.dims[2]), strides.push_back(py::ssize_t(s.dims[0]) * s.dims[1]);
  return view(s.solid.data(), shape, strides, self);
}

}  // namespace

PYBIND11_MODULE(poresph, m) {
  m.doc() = "poresph: diffusive tortuosity of porous media by pore-scale SPH (README.md, Python)";
  m.attr("__version__") = poresph::kVersion;
  py::register_exception<poresph::MediumError>(m, "MediumError", PyExc_ValueError);
  py::register_exception<g::PackError>(m, "PackError", PyExc_ValueError);

  py::class_<PyMedium>(m, "Medium",
                       "A medium: the particle set the solver reads, the column's solid mask and the provenance "
                       "(docs/MEDIUM_FORMAT.md). Arrays are read-only views of the medium's own memory.")
      .def_property_readonly("dim", [](const PyMedium& p) { return p.medium.particles.dim; })
      .def_property_readonly("axis", [](const PyMedium& p) { return p.medium.particles.axis; },
                             "gradient axis of the column (0 = x, 1 = y, 2 = z)")
      .def_property_readonly("dx", [](const PyMedium& p) { return p.medium.particles.dx; })
      .def_property_readonly("lo", [](const PyMedium& p) { return p.medium.particles.lo; })
      .def_property_readonly("hi", [](const PyMedium& p) { return p.medium.particles.hi; })
      .def_property_readonly("periodic", [](const PyMedium& p) { return p.medium.particles.periodic; })
      .def_property_readonly("source", [](const PyMedium& p) { return p.source; },
                             "the file it was read from, or the call that made it")
      .def_property_readonly(
          "positions",
          [](const py::object& self) {
            const auto& x = self.cast<const PyMedium&>().medium.particles.position;
            return view(x.empty() ? nullptr : x.front().data(), {py::ssize_t(x.size()), 3},
                        {py::ssize_t(sizeof(poresph::Vec3)), py::ssize_t(sizeof(double))}, self);
          },
          "(N, 3) particle positions [m]")
      .def_property_readonly(
          "kind",
          [](const py::object& self) {
            const auto& k = self.cast<const PyMedium&>().medium.particles.kind;
            static_assert(sizeof(poresph::Kind) == sizeof(std::int32_t), "Kind is stored as int32");
            return view(reinterpret_cast<const std::int32_t*>(k.data()), {py::ssize_t(k.size())}, {4}, self);
          },
          "(N,) int32: 0 fluid, 1 inlet boundary, 2 outlet boundary")
      .def_property_readonly(
          "volume", [](const py::object& self) { return particleDoubles(self, &poresph::ParticleSet::volume); },
          "(N,) particle volumes [m^dim]")
      .def_property_readonly(
          "diffusivity", [](const py::object& self) { return particleDoubles(self, &poresph::ParticleSet::diffusivity); },
          "(N,) particle diffusivities relative to D_e")
      .def_property_readonly("solid", &solidView, "uint8 solid mask (1 = solid), shape (nx, ny[, nz]) indexed [x, y, z]")
      .def_property_readonly(
          "pore",
          [](const py::object& self) {
            py::array solid = solidView(self);
            return py::array(solid.attr("__eq__")(0));
          },
          "bool pore mask (a new array, closed pores included), shape (nx, ny[, nz]) indexed [x, y, z]; "
          "the gradient runs along the last axis")
      .def_property_readonly("info", [](const PyMedium& p) { return infoDict(p.medium.info); },
                             "porosities, closed pores, generator, its parameters (seed among them)")
      .def("__len__", [](const PyMedium& p) { return p.medium.particles.size(); })
      .def("__repr__", [](const PyMedium& p) {
        std::ostringstream s;
        const auto& q = p.medium.particles;
        s << "<poresph.Medium " << q.dim << "-D, " << q.size() << " particles, dx = " << q.dx << " m, porosity "
          << p.medium.info.porosity << ", from " << p.source << ">";
        return s.str();
      });

  m.def(
      "tortuosity",
      [](const py::object& image, const std::optional<double>& dx, const py::object& axis, const std::string& method,
         const std::optional<double>& pore_value, const std::optional<double>& threshold, bool pore_below,
         bool pore_above, const std::string& periodic, double h_factor, double De,
         const std::optional<std::string>& lateral, const std::string& integrator,
         const std::optional<std::vector<double>>& tv, int threads, const py::object& crop, const py::object& coarsen,
         const py::object& raw_dims, const py::object& raw_type, const py::object& raw_endian) {
        return tortuosity(image, dx, axis, method, pore_value, threshold, pore_below, pore_above, periodic, h_factor, De,
                          lateral, integrator, tv, threads, {crop, coarsen, raw_dims, raw_type, raw_endian});
      },
      py::arg("image"), py::arg("dx") = py::none(), py::kw_only(), py::arg("axis") = py::none(),
      py::arg("method") = "steady", py::arg("pore_value") = py::none(), py::arg("threshold") = py::none(),
      py::arg("pore_below") = false, py::arg("pore_above") = false, py::arg("periodic") = "none",
      py::arg("h_factor") = 1.0, py::arg("De") = 1e-9, py::arg("lateral") = py::none(), py::arg("integrator") = "heun",
      py::arg("tv") = py::none(), py::arg("threads") = 0, py::arg("crop") = py::none(), py::arg("coarsen") = py::none(),
      py::arg("raw_dims") = py::none(), py::arg("raw_type") = py::none(), py::arg("raw_endian") = py::none(),
      "Tortuosity of a segmented image (2-D or 3-D array indexed [x, y, z], any dtype and memory order; or the path "
      "of an image file as mkmedium --image takes it) or a poresph.Medium, by mkmedium --image's and sphdiff's path: "
      "a dict with report.json's keys.\n"
      "method: 'steady' (sphdiff --steady-only), 'transient' (sphdiff's default: fitted tau and tau_steady) or "
      "'tensor' (the steady column and the tensor of a medium periodic along every axis: periodic='all').");
  m.def(
      "medium_from_image",
      [](const py::object& image, const std::optional<double>& dx, const py::object& axis,
         const std::optional<double>& pore_value, const std::optional<double>& threshold, bool pore_below,
         bool pore_above, const std::string& periodic, double h_factor, bool keep_closed, const py::object& crop,
         const py::object& coarsen, const py::object& raw_dims, const py::object& raw_type, const py::object& raw_endian) {
        return mediumFromImage(image, dx, axis, pore_value, threshold, pore_below, pore_above, periodic, h_factor,
                               keep_closed, {crop, coarsen, raw_dims, raw_type, raw_endian});
      },
      py::arg("image"), py::arg("dx") = py::none(), py::kw_only(), py::arg("axis") = py::none(),
      py::arg("pore_value") = py::none(), py::arg("threshold") = py::none(), py::arg("pore_below") = false,
      py::arg("pore_above") = false, py::arg("periodic") = "none", py::arg("h_factor") = 1.0,
      py::arg("keep_closed") = false, py::arg("crop") = py::none(), py::arg("coarsen") = py::none(),
      py::arg("raw_dims") = py::none(), py::arg("raw_type") = py::none(), py::arg("raw_endian") = py::none(),
      "The medium mkmedium --image makes of an array or an image file (TIFF, a directory or glob of 2-D TIFF slices, "
      ".npy, raw with raw_dims=(X, Y[, Z]), raw_type=, raw_endian=); crop=((x0, x1), (y0, y1)[, (z0, z1)]) and "
      "coarsen=N as --crop and --coarsen; the gradient axis becomes the column's last.");
  m.def(
      "read_medium",
      [](const std::string& path) {
        poresph::Medium medium;
        {
          py::gil_scoped_release release;
          medium = poresph::readMedium(path);
        }
        return PyMedium{std::move(medium), path};
      },
      py::arg("path"), "Reads and validates a medium.vdb (raises poresph.MediumError, a ValueError).");
  m.def(
      "write_medium",
      [](const std::string& path, const PyMedium& medium) {
        py::gil_scoped_release release;
        poresph::writeMedium(path, medium.medium);
      },
      py::arg("path"), py::arg("medium"),
      "Writes a medium.vdb through a temporary file renamed on success (never a partial file).");
  m.def("plates", &plates, py::kw_only(), py::arg("size") = py::none(), py::arg("dx") = py::none(),
        py::arg("porosity") = py::none(), py::arg("count") = 0, py::arg("angle") = 0.0, py::arg("azimuth") = 0.0,
        py::arg("spin") = "random", py::arg("plate_length") = std::make_pair(2e-3, 3e-3),
        py::arg("plate_width") = std::make_pair(1.6e-3, 2.4e-3),
        py::arg("plate_thickness") = std::make_pair(0.4e-3, 0.8e-3), py::arg("centres") = "dilated",
        py::arg("periodic") = "none", py::arg("seed") = 1, py::arg("h_factor") = 1.0,
        py::arg("keep_closed") = false, py::arg("subvoxel") = false,
        "mkmedium --plates (lengths in metres, angles in degrees; subvoxel=True: --subvoxel on): a Medium.");
  m.def("spheres", &spheres, py::kw_only(), py::arg("size") = py::none(), py::arg("dx") = py::none(),
        py::arg("porosity") = py::none(), py::arg("sphere_count") = py::none(),
        py::arg("diameter") = std::make_pair(1e-3, 2.5e-3), py::arg("distribution") = "uniform",
        py::arg("friction") = 0.5, py::arg("restitution") = 0.5, py::arg("periodic") = "none", py::arg("seed") = 1,
        py::arg("h_factor") = 1.0, py::arg("keep_closed") = false, py::arg("subvoxel") = false,
        "mkmedium --spheres (a DEM-packed sphere column, lengths in metres; subvoxel=True: --subvoxel on): a Medium.");
  m.def("inline", &inlineArray, py::kw_only(), py::arg("dim") = 2, py::arg("size") = py::none(),
        py::arg("dx") = py::none(), py::arg("radius") = py::none(), py::arg("porosity") = py::none(),
        py::arg("pitch") = 3e-3, py::arg("periodic") = "none", py::arg("h_factor") = 1.0,
        py::arg("keep_closed") = false, py::arg("subvoxel") = false,
        "mkmedium --inline (circles or spheres on a square lattice; subvoxel=True: --subvoxel on): a Medium.");
}
