// module.cpp: rayfilm's Python extension (`rayfilm._rayfilm`, nanobind), the same C++ core as the
// command line: scenes, the host film as numpy views, renders on any device, the image files.
// python/rayfilm/__init__.py is the API users see (docstrings, the Image array, keyword
// defaults); this module holds what touches C++.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>

#include "device/device_error.h"
#include "film/film.h"
#include "film/film_file.h"
#include "film/image_file.h"
#include "film/image_tools.h"
#include "film/output.h"
#include "film/placement.h"
#include "job/render_job.h"
#include "job/summary.h"
#include "render/checkpoint.h"
#include "render/integrator.h"
#include "render/multi_device.h"
#include "render/render_options.h"
#include "scene/builtin.h"
#include "scene/scene_error.h"
#include "scene/scene_file.h"
#include "util/cpus.h"
#include "util/index_range.h"
#include "util/paths.h"
#include "util/threads.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using Identity = std::vector<std::pair<std::string, std::string>>;
using Rgb = nb::ndarray<nb::numpy, float, nb::ndim<3>>;
using RgbIn = nb::ndarray<const float, nb::ndim<3>, nb::c_contig, nb::device::cpu>;

PyObject* g_scene_error = nullptr;
PyObject* g_device_error = nullptr;

// Python's spelling of an option in messages: spp for --spp, max_depth for --max-depth.
std::string python_name(const std::string& flag) {
  if (flag == "--no-morton") return "morton=False";
  if (flag == "--bootstrap-samples") return "bootstrap_samples";
  if (flag == "--staging-buffers") return "staging_buffers";
  std::string n = flag.substr(flag.find_first_not_of('-'));
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

struct PyScene {
  rf::Scene scene;
};

// The host film with what renders into it need to continue it: the identity of the render
// that filled it and the sample-index ranges it holds.
struct PyFilm {
  std::unique_ptr<rf::MemoryFilm> film;
  Identity identity;  // empty: no render's, or a mix (then it is not continued)
  std::vector<rf::IndexRange> ranges;
  bool chains = false;  // filled by Markov chains: not continued by index
  // The files the scenes rendered into it were read from: its image is never written over one.
  std::vector<rf::Scene::Input> inputs;
  // The identity of what it holds, kept when films of several seeds are added (identity is then
  // cleared): the same scene, integrator, size and depths, which Film.add requires.
  Identity family;

  bool empty() const { return film->paths(rf::Estimator::Camera) == 0 && film->paths(rf::Estimator::Light) == 0; }
  // The samples a continuing render starts at: the end of [0, n), or -1 when the film does not
  // hold one contiguous range of one render.
  int64_t continues_at() const {
    if (chains || identity.empty() || ranges.size() != 1 || ranges[0].begin != 0) return -1;
    return static_cast<int64_t>(ranges[0].end);
  }
};

// The host memory `bytes` take, refused (std::invalid_argument naming `what`) where more than the
// host has for them: a film in memory is touched page by page as records land, and a film past
// what the host has ends the interpreter by the kernel's OOM killer, not with an exception.
void check_fits(const std::string& what, uint64_t bytes) {
  const uint64_t available = rf::host_memory_available();
  if (bytes > available)
    throw std::invalid_argument(what + " takes " + std::to_string(bytes >> 20) + " MiB, more than the " +
                                std::to_string(available >> 20) +
                                " MiB the host has for it (the command line renders such films out of core)");
}
std::unique_ptr<rf::MemoryFilm> new_film(int width, int height, int threads) {
  check_fits("a " + std::to_string(width) + "x" + std::to_string(height) + " film",
             static_cast<uint64_t>(width) * static_cast<uint64_t>(height) * sizeof(float4));
  return std::make_unique<rf::MemoryFilm>(width, height, true, threads);
}

Rgb new_rgb(int width, int height) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
  check_fits("a " + std::to_string(width) + "x" + std::to_string(height) + " image", n * sizeof(float));
  float* data = new float[n];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<float*>(p); });
  return Rgb(data, {static_cast<size_t>(height), static_cast<size_t>(width), 3}, owner);
}

rf::Image image_of(const RgbIn& a) {
  if (a.shape(2) != 3) throw std::invalid_argument("an image is an array of shape (height, width, 3)");
  if (a.shape(0) < 1 || a.shape(1) < 1 || a.shape(0) > 65535 || a.shape(1) > 65535)
    throw std::invalid_argument("an image's width and height must be between 1 and 65535");
  rf::Image img;
  img.height = static_cast<int>(a.shape(0));
  img.width = static_cast<int>(a.shape(1));
  img.rgb.assign(a.data(), a.data() + a.size());
  return img;
}

Rgb rgb_of(const rf::Image& img) {
  Rgb out = new_rgb(img.width, img.height);
  std::copy(img.rgb.begin(), img.rgb.end(), out.data());
  return out;
}

// Film's arguments, converted here with one-line TypeErrors that name them: nanobind's own
// message for an argument of the wrong type lists every signature over several lines.
std::string short_repr(nb::handle v) {
  std::string r = nb::cast<std::string>(nb::repr(v));
  return r.size() > 60 ? r.substr(0, 57) + "..." : r;
}
int64_t arg_whole(nb::handle v, const std::string& name) {
  if (!PyLong_Check(v.ptr()) || PyBool_Check(v.ptr()))
    throw nb::type_error((name + "=" + short_repr(v) + ": expected a whole number").c_str());
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow) throw std::invalid_argument(name + "=" + short_repr(v) + ": out of range");
  return x;
}
float arg_number(nb::handle v, const std::string& name) {
  if (PyBool_Check(v.ptr()) || !(PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr())))
    throw nb::type_error((name + "=" + short_repr(v) + ": expected a number").c_str());
  const double x = PyFloat_AsDouble(v.ptr());
  if (!std::isfinite(x)) throw std::invalid_argument(name + "=" + short_repr(v) + ": expected a finite number");
  return static_cast<float>(x);
}
std::string arg_string(nb::handle v, const std::string& name) {
  if (!PyUnicode_Check(v.ptr())) throw nb::type_error((name + "=" + short_repr(v) + ": expected a string").c_str());
  return nb::cast<std::string>(v);
}
// A path: a str or an os.PathLike (os.fspath's own one-line TypeError for anything else).
std::string arg_path(nb::handle v) {
  nb::object p = nb::module_::import_("os").attr("fspath")(v);
  if (!PyUnicode_Check(p.ptr()))
    throw nb::type_error(("path=" + short_repr(v) + ": expected a str path, not bytes").c_str());
  return nb::cast<std::string>(p);
}
std::map<std::string, std::string> arg_metadata(nb::handle v) {
  std::map<std::string, std::string> m;
  if (!nb::try_cast(v, m))
    throw nb::type_error(("metadata=" + short_repr(v) + ": expected a dict of str to str").c_str());
  return m;
}

// An identity but its seed: films of several seeds of one render add to their average.
Identity without_seed(const Identity& id) {
  Identity out;
  for (const auto& kv : id)
    if (kv.first != "seed") out.push_back(kv);
  return out;
}

// Why a film's sums and counts cannot be a render's (they are writable from Python: .sums,
// .paths), or "": every sum finite and not negative, and a film of one render counting the
// samples of its ranges per estimator its integrator feeds.
std::string sums_problem(const PyFilm& f) {
  const rf::PixelSums p = f.film->pixel_sums();
  for (size_t i = 0; i < static_cast<size_t>(p.width) * p.height; ++i) {
    const float4& v = p.pixels[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || v.x < 0 || v.y < 0 || v.z < 0)
      return "holds a pixel (" + std::to_string(i % p.width) + ", " + std::to_string(i / p.width) +
             ") whose sums are negative or not finite";
  }
  if (f.identity.empty() || f.chains) return "";
  std::string name;
  for (const auto& [k, v] : f.identity)
    if (k == "integrator") name = v;
  const rf::Integrator* integ = rf::find_integrator(name);
  const uint64_t n = rf::ranges_size(f.ranges);
  if (integ && (f.film->paths(rf::Estimator::Camera) != n * integ->paths_per_sample(rf::Estimator::Camera) ||
                f.film->paths(rf::Estimator::Light) != n * integ->paths_per_sample(rf::Estimator::Light)))
    return "counts " + std::to_string(f.film->paths(rf::Estimator::Camera)) + " camera and " +
           std::to_string(f.film->paths(rf::Estimator::Light)) + " light paths for the " + std::to_string(n) +
           " samples of its ranges";
  return "";
}

// An image of a film is never written over a file its scenes were read from (the command's rule,
// util/paths.h).
void check_not_an_input(const std::string& path, const std::vector<rf::Scene::Input>& inputs) {
  rf::FileRoles roles;
  for (const rf::Scene::Input& in : inputs) roles.input(in.path, in.what);
  roles.output(path, "path");
}

// rayfilm.write's options; throws for an unknown compression or exposure
rf::OutputOptions output_options(float exposure, const std::string& compression, bool half,
                                 const std::map<std::string, std::string>& metadata) {
  if (!std::isfinite(exposure) || std::fabs(exposure) > rf::kMaxExposureStops)
    throw std::invalid_argument("exposure must be a finite number of stops, at most 64 either way");
  rf::exr_compression_from_name(compression);
  rf::OutputOptions opt;
  opt.exposure = exposure;
  opt.exr_compression = compression;
  opt.exr_half = half;
  opt.metadata = metadata;
  return opt;
}

nb::dict device_dict(const rf::DeviceDesc& d, bool is_default) {
  nb::dict x;
  x["index"] = d.index;
  x["name"] = d.name;
  x["kind"] = d.kind;
  x["platform"] = d.platform;
  x["type"] = d.type;
  x["compute_units"] = d.compute_units;
  x["memory_bytes"] = d.global_mem;
  if (d.kind != "native") x["max_buffer_bytes"] = d.max_alloc;
  x["details"] = d.details;
  x["default"] = is_default;
  x["spec"] = d.kind == "native" ? std::string("cpu") : std::to_string(d.index);
  return x;
}

std::string summary_text(const rf::DeviceDesc& dev, const rf::RenderSettings& s, const rf::RenderStats& st, int w,
                         int h) {
  char* buf = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&buf, &size);
  if (!f) return "";
  rf::print_summary(f, dev, s, st, w, h);
  std::fclose(f);
  std::string out(buf, size);
  std::free(buf);
  return out;
}

nb::dict summary_dict(const rf::DeviceSet& devices, const rf::RenderSettings& s, const rf::RenderStats& st, int w,
                      int h) {
  const rf::Integrator& integ = *s.integrator;
  nb::dict d;
  d["integrator"] = integ.name();
  d["unit"] = std::string(integ.unit());
  d["device"] = devices.names();
  d["width"] = w;
  d["height"] = h;
  d["samples"] = st.samples;
  d["first_index"] = s.first_index;
  d["seed"] = s.seed;
  d["max_depth"] = s.max_depth;
  d["stopped"] = st.stopped;
  d["seconds"] = st.seconds;
  d["setup_seconds"] = st.setup_seconds;
  const double rendered = static_cast<double>(st.samples - st.resumed);
  d["samples_per_second"] = st.seconds > 0 ? rendered / st.seconds : 0.0;
  d["batch"] = st.batch;
  d["batches"] = st.batches;
  d["records"] = st.pipeline.records;
  d["records_per_second"] = st.seconds > 0 ? static_cast<double>(st.pipeline.records) / st.seconds : 0.0;
  nb::dict film;
  film["added"] = st.pipeline.film.added;
  film["empty"] = st.pipeline.film.empty;
  film["zero"] = st.pipeline.film.zero;
  film["rejected_coords"] = st.pipeline.film.rejected_coords;
  film["rejected_nonfinite"] = st.pipeline.film.rejected_nonfinite;
  d["film_records"] = film;
  nb::dict time;
  time["device_compute"] = st.device.device_seconds;
  time["copy"] = st.device.copy_seconds;
  time["host_contribution"] = st.pipeline.contribute_seconds;
  time["waits"] = st.pipeline.wait_seconds;
  time["kernel_build"] = st.device.build_seconds;
  nb::dict stages;
  for (const auto& [name, sec] : st.device.stage_seconds) stages[name.c_str()] = sec;
  time["stages"] = stages;
  d["time"] = time;
  nb::dict mem;
  mem["staging"] = st.device.staging_bytes;
  mem["sampling"] = st.device.sampling_bytes;
  mem["scene"] = st.device.scene_bytes;
  mem["host_film"] = st.host_film_bytes;
  d["memory_bytes"] = mem;
  if (integ.chains()) {
    const rf::ChainStats& c = st.chains;
    nb::dict ch;
    ch["chains"] = c.chains;
    ch["steps"] = c.steps;
    ch["mutations"] = c.mutations;
    ch["bootstrap_samples"] = c.bootstrap;
    ch["b"] = c.b;
    ch["b_stderr"] = c.b_stderr;
    ch["bootstrap_seconds"] = c.bootstrap_seconds;
    ch["state_bytes"] = c.state_bytes;
    const rf::ChainCounters& k = c.counters;
    ch["large_step_acceptance"] =
        k.large_proposed ? static_cast<double>(k.large_accepted) / static_cast<double>(k.large_proposed) : 0.0;
    ch["small_step_acceptance"] =
        k.small_proposed ? static_cast<double>(k.small_accepted) / static_cast<double>(k.small_proposed) : 0.0;
    d["chains"] = ch;
  }
  if (!st.shares.empty()) {
    nb::list shares;
    for (const rf::DeviceShare& x : st.shares) {
      nb::dict y;
      y["device"] = x.name;
      y["samples"] = x.samples;
      y["seconds"] = x.seconds;
      shares.append(y);
    }
    d["devices"] = shares;
  }
  d["report"] = summary_text(devices.backends.front()->desc(), s, st, w, h);
  return d;
}

// The render itself runs on a thread of its own; the calling thread keeps the GIL only to ask
// for Ctrl-C (PyErr_CheckSignals, which only the main thread can answer) and to call the
// progress callback, every 50 ms. Either one stops the render at its next batch boundary.
struct Poller {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
};

nb::tuple render(PyScene& py_scene, std::optional<std::string> integrator, std::optional<uint64_t> spp,
                 std::optional<uint64_t> samples, std::optional<std::pair<int, int>> res, std::optional<int> max_depth,
                 std::optional<int> rr_depth, std::optional<uint32_t> seed, std::string device,
                 std::optional<int> threads, PyFilm* film_in, nb::object progress, bool print_progress,
                 std::optional<double> time, bool hide_emitters, std::string filter, std::optional<float> large_step,
                 std::optional<uint64_t> bootstrap, std::optional<uint32_t> chains, std::optional<uint32_t> batch,
                 std::optional<std::string> image_sampler, bool morton) {
  rf::Scene scene = py_scene.scene;  // resolve_render may set its filter
  rf::JobRequest req;
  rf::RenderOptions& o = req.options;
  o.name_of = python_name;
  o.integrator = integrator;
  o.spp = spp;
  o.samples = samples;
  if (res) o.width = res->first, o.height = res->second;
  if (film_in && !res) o.width = film_in->film->width(), o.height = film_in->film->height();
  o.max_depth = max_depth;
  o.rr_depth = rr_depth;
  o.seed = seed;
  o.hide_emitters = hide_emitters;
  o.filter = filter;
  o.large_step = large_step;
  o.bootstrap = bootstrap;
  o.chains = chains;
  o.batch = batch;
  o.image_sampler = image_sampler;
  o.no_morton = !morton;
  o.time_budget = time;
  o.device = device;
  o.threads = threads;
  // The film: the one given (continued where it holds samples), else a new one in memory.
  std::unique_ptr<PyFilm> own;
  PyFilm* film = film_in;
  if (film_in) {
    req.film = film_in->film.get();
    if (!film_in->empty()) {
      req.continues = true;
      req.continue_identity = film_in->identity;
      req.continue_at = film_in->continues_at();
    }
  } else {
    req.make_film = [&own](int w, int h, int threads) -> rf::Film* {
      own = std::make_unique<PyFilm>();
      own->film = new_film(w, h, threads);
      return own->film.get();
    };
  }
  const std::unique_ptr<rf::RenderJob> job = rf::RenderJob::plan(scene, req);
  if (!film) film = own.get();
  const rf::RenderSettings& s = job->settings();
  const bool chain_render = s.integrator->chains();
  std::atomic<uint64_t> completed{0};
  std::atomic<bool> cancel{false};
  rf::JobCallbacks cb;
  cb.completed = &completed;
  cb.quiet = !print_progress;
  cb.stop = [&cancel] { return cancel.load(); };
  rf::RenderStats st;
  std::exception_ptr error;
  Poller poll;
  std::optional<nb::python_error> python_error;
  bool interrupted = false;
  {
    std::thread worker = rf::start_thread("the render", [&] {
      try {
        st = job->run(cb);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(poll.m);
      poll.done = true;
      poll.cv.notify_all();
    });
    for (;;) {
      {
        nb::gil_scoped_release unlocked;
        std::unique_lock<std::mutex> lock(poll.m);
        poll.cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return poll.done; });
        if (poll.done) break;
      }
      if (cancel.load()) continue;
      if (PyErr_CheckSignals() != 0) {
        // Ctrl-C: the render stops at its next batch; the film keeps what was done
        interrupted = PyErr_ExceptionMatches(PyExc_KeyboardInterrupt);
        python_error.emplace();
        cancel.store(true);
        continue;
      }
      if (progress.is_none()) continue;
      try {
        nb::object r = progress(completed.load(), s.samples);
        if (r.ptr() == Py_False) cancel.store(true);
      } catch (nb::python_error& e) {
        python_error.emplace(std::move(e));
        cancel.store(true);
      }
    }
    nb::gil_scoped_release unlocked;
    worker.join();
  }
  if (error) std::rethrow_exception(error);
  if (python_error && !interrupted) throw std::move(*python_error);
  if (!progress.is_none() && !interrupted && !python_error) progress(completed.load(), s.samples);
  python_error.reset();  // a KeyboardInterrupt: the Python side raises it, with the film
  if (st.samples > 0) {  // records that never reached the film: a warning, or no image at all
    const std::string warning = rf::dropped_records_warning(st, s.film);
    if (!warning.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw nb::python_error();
  }
  // What the film now holds: this render's identity and its ranges.
  const uint64_t done = st.samples;  // of this call (a fresh render starts at its first index)
  for (const rf::Scene::Input& in : scene.inputs) film->inputs.push_back(in);
  if (done > 0) {
    film->identity = job->identity();
    film->family = job->identity();
    film->chains = chain_render;
    if (!chain_render) {
      if (film->ranges.empty())
        film->ranges.push_back({s.first_index, s.first_index + done});
      else
        film->ranges.back().end += done;
    }
  }
  st.host_film_bytes = film->film->bytes();
  nb::dict summary = summary_dict(job->devices(), s, st, job->width(), job->height());
  summary["interrupted"] = interrupted;
  nb::object film_obj = own ? nb::cast(own.release(), nb::rv_policy::take_ownership) : nb::find(film_in);
  return nb::make_tuple(film_obj, summary);
}

// "FILE:LINE: what" (or "FILE: what") from a SceneError's message.
void scene_error_location(const std::string& what, nb::object& exc) {
  static const std::regex located(R"(^(.+?):(\d+): )");
  std::smatch m;
  if (std::regex_search(what, m, located)) {
    nb::setattr(exc, "file", nb::str(m[1].str().c_str()));
    nb::setattr(exc, "line", nb::int_(std::stol(m[2].str())));
    return;
  }
  const size_t colon = what.find(": ");
  if (colon == std::string::npos)
    nb::setattr(exc, "file", nb::none());
  else
    nb::setattr(exc, "file", nb::str(what.substr(0, colon).c_str()));
  nb::setattr(exc, "line", nb::none());
}

}  // namespace

NB_MODULE(_rayfilm, m) {
  m.doc() = "rayfilm's C++ core (the rayfilm package wraps it: use `import rayfilm`)";

  g_scene_error = PyErr_NewExceptionWithDoc(
      "rayfilm.SceneError",
      "A scene file or an asset it names is bad: .file and .line say where (line None where none applies).",
      PyExc_ValueError, nullptr);
  g_device_error = PyErr_NewExceptionWithDoc("rayfilm.DeviceError",
                                             "A device failed (out of memory, a driver error, a lost device).",
                                             PyExc_RuntimeError, nullptr);
  m.attr("SceneError") = nb::handle(g_scene_error);
  m.attr("DeviceError") = nb::handle(g_device_error);
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const rf::SceneError& e) {
      nb::object exc = nb::borrow(g_scene_error)(nb::str(e.what()));
      scene_error_location(e.what(), exc);
      PyErr_SetObject(g_scene_error, exc.ptr());
    } catch (const rf::DeviceError& e) {
      PyErr_SetString(g_device_error, e.what());
    }
  });

  m.def(
      "devices",
      [] {
        const std::vector<rf::DeviceDesc> all = rf::list_all_devices();
        const rf::DeviceDesc def = rf::select_device_desc(all, "");
        nb::list out;
        for (const rf::DeviceDesc& d : all) out.append(device_dict(d, d.index == def.index));
        return out;
      },
      "The devices: the native CPU device and every OpenCL device.");

  nb::class_<PyScene>(m, "Scene", "A loaded scene (rayfilm.load_file, rayfilm.load_builtin).")
      .def_prop_ro("name", [](const PyScene& s) { return s.scene.name; })
      .def_prop_ro(
          "width", [](const PyScene& s) { return s.scene.default_width; }, "The film's width in the file.")
      .def_prop_ro("height", [](const PyScene& s) { return s.scene.default_height; })
      .def_prop_ro(
          "triangles",
          [](const PyScene& s) {
            size_t n = 0;
            for (const rf::Mesh& mesh : s.scene.meshes) n += mesh.indices.size() / 3;
            return n;
          },
          "Triangles over every shape.")
      .def_prop_ro(
          "warnings", [](const PyScene& s) { return s.scene.warnings; }, "What the loader accepted with a caveat.")
      .def_prop_ro(
          "hints",
          [](const PyScene& s) {
            const rf::RenderHints& h = s.scene.hints;
            nb::dict d;
            if (!h.integrator.empty()) d["integrator"] = h.integrator;
            if (h.max_depth != 0) d["max_depth"] = h.max_depth;
            if (h.rr_depth >= 0) d["rr_depth"] = h.rr_depth;
            if (h.spp) d["spp"] = h.spp;
            if (h.has_seed) d["seed"] = h.seed;
            if (h.hide_emitters) d["hide_emitters"] = true;
            if (h.time_limit > 0) d["time"] = h.time_limit;
            return d;
          },
          "What the scene file chooses for a render (its <integrator>, <sampler>), where it does.")
      .def("__repr__", [](const PyScene& s) {
        size_t n = 0;
        for (const rf::Mesh& mesh : s.scene.meshes) n += mesh.indices.size() / 3;
        return "<rayfilm.Scene '" + s.scene.name + "' " + std::to_string(s.scene.default_width) + "x" +
               std::to_string(s.scene.default_height) + ", " + std::to_string(n) + " triangles>";
      });

  m.def(
      "load_file",
      [](const std::string& path, const std::map<std::string, std::string>& defines) {
        auto s = std::make_unique<PyScene>();
        s->scene = rf::load_scene_file(path, defines, "keyword arguments (<default> values)");
        return s.release();
      },
      "path"_a, "defines"_a, nb::rv_policy::take_ownership);
  m.def(
      "load_builtin",
      [](const std::string& name) {
        auto s = std::make_unique<PyScene>();
        s->scene = rf::builtin_scene(name);
        return s.release();
      },
      "name"_a, nb::rv_policy::take_ownership);
  m.def("builtin_names", &rf::builtin_scene_names);
  m.def("integrator_names", [] { return rf::integrator_names(); });

  nb::class_<PyFilm>(m, "Film",
                     "The host film: unnormalized RGB sums per pixel and the path counts of the camera and light\n"
                     "estimators (pixel = sum * W * H / N). Renders add into it (render(..., film=f)); a film that\n"
                     "holds one render's samples is continued by the next render of the same scene and options.")
      .def(
          "__init__",
          [](PyFilm* f, nb::handle w, nb::handle h, nb::handle t) {
            const int64_t width = arg_whole(w, "width"), height = arg_whole(h, "height"),
                          threads = arg_whole(t, "threads");
            if (width < 1 || height < 1 || width > RF_MAX_IMAGE_DIM || height > RF_MAX_IMAGE_DIM)
              throw std::invalid_argument("Film: width and height must be between 1 and 65535");
            if (threads < 1 || threads > rf::kMaxThreads)
              throw std::invalid_argument("Film: threads must be between 1 and " + std::to_string(rf::kMaxThreads));
            auto film = new_film(static_cast<int>(width), static_cast<int>(height), static_cast<int>(threads));
            new (f) PyFilm();
            f->film = std::move(film);
          },
          "width"_a, "height"_a, "threads"_a = nb::int_(1),
          "A black film of width x height pixels; `threads` add the records into it (more pay with a GPU).")
      .def_prop_ro("width", [](const PyFilm& f) { return f.film->width(); })
      .def_prop_ro("height", [](const PyFilm& f) { return f.film->height(); })
      .def_prop_ro(
          "sums",
          [](nb::handle self) {
            PyFilm& f = nb::cast<PyFilm&>(self);
            const rf::PixelSums p = f.film->pixel_sums();
            // float4 per pixel: RGB and a padding channel, skipped by the strides (in floats)
            return nb::ndarray<nb::numpy, float, nb::ndim<3>>(reinterpret_cast<float*>(p.pixels),
                                                              {p.height, p.width, 3}, self,
                                                              {4 * static_cast<int64_t>(p.width), 4, 1});
          },
          nb::rv_policy::reference_internal,
          "The sums as a writable numpy view (height, width, 3) of float32, without a copy.")
      .def_prop_ro(
          "paths",
          [](nb::handle self) {
            PyFilm& f = nb::cast<PyFilm&>(self);
            return nb::ndarray<nb::numpy, uint64_t, nb::ndim<1>>(f.film->path_counts(), {2}, self);
          },
          nb::rv_policy::reference_internal,
          "The path counts [camera, light] as a numpy view of two uint64, without a copy.")
      .def_prop_ro(
          "scale", [](const PyFilm& f) { return f.film->scale(); }, "W * H / N: sums to radiance.")
      .def_prop_ro(
          "data_address", [](const PyFilm& f) { return reinterpret_cast<uintptr_t>(f.film->pixel_sums().pixels); },
          "The address of the sums in memory (the views' data pointer).")
      .def_prop_ro(
          "ranges",
          [](const PyFilm& f) {
            std::vector<std::pair<uint64_t, uint64_t>> r;
            for (const rf::IndexRange& x : f.ranges) r.emplace_back(x.begin, x.end);
            return r;
          },
          "The sample-index ranges [begin, end) of the render the film holds.")
      .def_prop_ro(
          "identity", [](const PyFilm& f) { return f.identity; },
          "What the render it holds depends on (scene hash, integrator, size, depths, seed, ...); empty\n"
          "for a film of no render or of several.")
      .def(
          "image",
          [](const PyFilm& f) {
            Rgb out = new_rgb(f.film->width(), f.film->height());
            rf::film_rgb(*f.film, out.data());
            return out;
          },
          "The normalized image, a new float32 array (height, width, 3): the values an EXR of it holds.")
      .def(
          "add",
          [](PyFilm& f, nb::handle other) {
            PyFilm* op = nullptr;
            if (!nb::try_cast(other, op) || !op)
              throw nb::type_error(("Film.add: other=" + short_repr(other) + ": expected a rayfilm.Film").c_str());
            const PyFilm& o = *op;
            if (&f == &o) throw std::invalid_argument("Film.add: a film cannot be added to itself");
            if (o.film->width() != f.film->width() || o.film->height() != f.film->height())
              throw std::invalid_argument("Film.add: the films' sizes differ");
            // Films of one scene and integrator add (other seeds: to their average); films of
            // two scenes, integrators or depths do not make an image of anything.
            const std::string diff =
                rf::compare_identity(without_seed(f.family), without_seed(o.family), "this film", "the other");
            if (!f.family.empty() && !o.family.empty() && !diff.empty())
              throw std::invalid_argument("Film.add: the films are renders of different things (" + diff + ")");
            const std::string problem = sums_problem(o);
            if (!problem.empty()) throw std::invalid_argument("Film.add: the other film " + problem);
            const bool was_empty = f.empty();
            // The sum is still one render's where both are the same render's disjoint ranges.
            bool same = !f.chains && !o.chains && !o.identity.empty() &&
                        (was_empty || rf::compare_identity(f.identity, o.identity).empty());
            std::vector<rf::IndexRange> ranges = f.ranges;
            ranges.insert(ranges.end(), o.ranges.begin(), o.ranges.end());
            std::sort(ranges.begin(), ranges.end(),
                      [](const rf::IndexRange& a, const rf::IndexRange& b) { return a.begin < b.begin; });
            std::vector<rf::IndexRange> merged;
            for (const rf::IndexRange& r : ranges) {
              if (!merged.empty() && r.begin < merged.back().end) same = false;  // overlap
              if (!merged.empty() && r.begin == merged.back().end)
                merged.back().end = r.end;
              else
                merged.push_back(r);
            }
            f.film->merge(*o.film);
            if (f.family.empty()) f.family = o.family;
            f.inputs.insert(f.inputs.end(), o.inputs.begin(), o.inputs.end());
            if (same) {
              f.identity = o.identity;
              f.ranges = merged;
            } else {
              f.identity.clear();
              f.ranges.clear();
              f.chains = f.chains || o.chains;
            }
          },
          "other"_a,
          "Adds another film of the same size (sums and path counts). Two disjoint parts of one render\n"
          "add to that render; films of different renders (other seeds) add to their average.")
      .def(
          "write",
          [](const PyFilm& f, nb::handle path_arg, nb::handle exposure, nb::handle compression, nb::handle half_arg,
             nb::handle metadata) {
            const std::string path = arg_path(path_arg);
            const bool half = PyObject_IsTrue(half_arg.ptr()) == 1;
            rf::OutputOptions opt = output_options(
                arg_number(exposure, "exposure"), arg_string(compression, "compression"), half, arg_metadata(metadata));
            const bool exr = rf::image_format_for(path, "path") == rf::ImageFormat::Exr;
            if (exr && !half && !f.identity.empty() && !f.chains) {
              rf::FilmProvenance prov;
              prov.identity = f.identity;
              prov.paths[0] = f.film->paths(rf::Estimator::Camera);
              prov.paths[1] = f.film->paths(rf::Estimator::Light);
              prov.ranges = f.ranges;
              rf::put_provenance(prov, opt.metadata);
            }
            rf::check_output_path(path, "path");
            check_not_an_input(path, f.inputs);
            nb::gil_scoped_release unlocked;
            rf::write_image(*f.film, path, opt);
          },
          "path"_a, "exposure"_a = nb::float_(0.0), "compression"_a = nb::str("zip"), "half"_a = nb::bool_(false),
          "metadata"_a = nb::dict(),
          "Writes the image as .exr, .pfm or .png (rayfilm.write); an EXR of one render's film carries its\n"
          "provenance, so that `rayfilm merge` and Film.read take it.")
      .def_static(
          "read",
          [](nb::handle path) {
            const rf::FilmFile file = rf::read_film_file(arg_path(path), rf::merge_paths_per_sample);
            auto f = std::make_unique<PyFilm>();
            f->film = new_film(file.width, file.height, 1);
            rf::add_film_file(file, *f->film);
            f->identity = file.provenance.identity;
            f->family = file.provenance.identity;
            f->ranges = file.provenance.ranges;
            return f.release();
          },
          "path"_a, nb::rv_policy::take_ownership,
          "A film from an EXR that rayfilm wrote of one render (its sums, counts and index ranges).");

  m.def("render", &render, "scene"_a, "integrator"_a.none(), "spp"_a.none(), "samples"_a.none(), "res"_a.none(),
        "max_depth"_a.none(), "rr_depth"_a.none(), "seed"_a.none(), "device"_a, "threads"_a.none(), "film"_a.none(),
        "progress"_a.none(), "print_progress"_a, "time"_a.none(), "hide_emitters"_a, "filter"_a, "large_step"_a.none(),
        "bootstrap_samples"_a.none(), "chains"_a.none(), "batch"_a.none(), "image_sampler"_a.none(), "morton"_a);

  m.def(
      "read_image",
      [](const std::string& path) {
        rf::Image img;
        {
          nb::gil_scoped_release unlocked;
          img = rf::read_linear_image(path);
        }
        return rgb_of(img);
      },
      "path"_a);
  m.def(
      "write_image",
      [](const RgbIn& a, const std::string& path, float exposure, const std::string& compression, bool half,
         const std::map<std::string, std::string>& metadata, const PyFilm* from) {
        const rf::OutputOptions opt = output_options(exposure, compression, half, metadata);
        rf::check_output_path(path, "path");
        if (from) check_not_an_input(path, from->inputs);
        const rf::Image img = image_of(a);
        uint64_t lost = 0;
        {
          nb::gil_scoped_release unlocked;
          lost = rf::write_linear_image(img, path, opt);
        }
        if (lost > 0) {
          const std::string w =
              std::to_string(lost) + " values of the image are not finite: black (white for +inf) in " + path;
          if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw nb::python_error();
        }
      },
      "image"_a, "path"_a, "exposure"_a, "compression"_a, "half"_a, "metadata"_a, "film"_a.none());
  m.def(
      "image_info",
      [](const std::string& path) {
        const rf::ImageInfo i = rf::read_image_info(path);
        nb::dict d;
        d["width"] = i.width;
        d["height"] = i.height;
        d["format"] = i.format;
        d["details"] = i.details;
        d["metadata"] = i.metadata;
        return d;
      },
      "path"_a);
  m.def(
      "diff",
      [](const RgbIn& a, const RgbIn& b) {
        const rf::DiffStats d = rf::diff_images(image_of(a), image_of(b));
        nb::dict x;
        x["values"] = d.values;
        x["differing"] = d.differing;
        x["mean_a"] = d.mean_a;
        x["mean_b"] = d.mean_b;
        x["mean_abs"] = d.mean_abs;
        x["rmse"] = d.rmse;
        x["relmse"] = d.relmse;
        x["max_abs"] = d.max_abs;
        x["max_at"] = nb::make_tuple(d.max_y, d.max_x, d.max_c);
        return x;
      },
      "a"_a, "b"_a);
  m.def(
      "error_image",
      [](const RgbIn& a, const RgbIn& b, double scale) {
        return rgb_of(rf::false_colour_error(image_of(a), image_of(b), scale));
      },
      "a"_a, "b"_a, "scale"_a);
}
