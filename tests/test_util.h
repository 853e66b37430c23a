// test_util.h: the device and render helpers shared by the tests.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "device/backend.h"
#include "device/device.h"
#include "device/native_backend.h"
#include "device/program.h"
#include "film/film.h"
#include "render/integrator.h"
#include "render/markov.h"
#include "render/render.h"
#include "scene/builtin.h"
#include "scene/scene.h"

namespace rf::test {

// The default OpenCL device (PoCL in CI). No device is a test failure, never a skip.
inline DeviceContext& device() {
  static std::unique_ptr<DeviceContext> ctx = [] {
    auto devs = list_devices();
    auto gpu = std::find_if(devs.begin(), devs.end(), [](const DeviceInfo& d) { return d.is_gpu; });
    return std::make_unique<DeviceContext>(gpu != devs.end() ? *gpu : devs.front());
  }();
  return *ctx;
}

inline cl_program test_program() {
  static Program p = build_program(device(), "rf_test.cl");
  return p.get();
}

template <typename T>
Mem upload(const std::vector<T>& v) {
  return device().create_buffer(v.size() * sizeof(T), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.data(), "test input");
}

template <typename T>
std::vector<T> download(cl_mem m, size_t n) {
  std::vector<T> v(n);
  RF_CL_CHECK(clEnqueueReadBuffer(device().compute(), m, CL_TRUE, 0, n * sizeof(T), v.data(), 0, nullptr, nullptr));
  return v;
}

// Compiles `s` with one triangle as its geometry: materials, textures and lights compiled as a
// scene compiles them, for tests of those alone.
inline CompiledScene compile_with_one_triangle(Scene s) {
  s.name = "probe";
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.indices = {0, 1, 2};
  s.meshes = {tri};
  CompiledScene cs = compile_scene(s);
  if (cs.data.empty()) cs.data.push_back(0.0f);  // a buffer that can be uploaded and indexed
  return cs;
}

// Under the sanitizers (make test-sanitize; tests/CMakeLists.txt defines RF_TEST_SANITIZED)
// the renders that converge images against a reference or another device (the Mitsuba parity
// scenes, native against OpenCL) take a quarter of the samples: there they run for the memory
// and undefined-behaviour checks of every scene's code path, which need no converged image; at
// full size they took 2280 of the sanitizer pass's 2980 test-seconds (CI, 2026-12-22). Their
// statistics stay valid at any sample count (the variances come from the renders' own spread);
// the release pass runs the full count.
#ifdef RF_TEST_SANITIZED
constexpr int kSanitizedSppDivisor = 4;
#else
constexpr int kSanitizedSppDivisor = 1;
#endif

// Whether `integrator` renders Markov chains (PSSMLT, MMLT): asked of the integrator itself.
inline bool is_chain(const std::string& integrator) {
  const Integrator* i = find_integrator(integrator);
  return i != nullptr && i->chains();
}
// A Metropolis integrator by name (plan_chains asks for one).
inline const ChainIntegrator& chain_integrator(const std::string& name) {
  return dynamic_cast<const ChainIntegrator&>(integrator_named(name));
}

inline void run_kernel(cl_kernel k, size_t n) {
  RF_CL_CHECK(clEnqueueNDRangeKernel(device().compute(), k, 1, nullptr, &n, nullptr, 0, nullptr, nullptr));
  RF_CL_CHECK(clFinish(device().compute()));
}

struct Rendered {
  std::unique_ptr<MemoryFilm> film;
  RenderStats stats;
};

// The devices renders run on: the default OpenCL device (PoCL in CI) and the native CPU
// device. No device is a test failure, never a skip.
enum class On { OpenCL, Native };
inline const char* on_name(On on) { return on == On::OpenCL ? "opencl" : "native"; }
inline Backend& backend(On on) {
  static std::unique_ptr<Backend> cl = [] {
    for (const DeviceDesc& d : list_all_devices())
      if (d.kind == "opencl") return open_backend(d);
    throw std::runtime_error("no OpenCL device: the tests need one (PoCL: apt-get install pocl-opencl-icd)");
  }();
  static std::unique_ptr<Backend> native = open_backend(describe_native_device());
  return on == On::OpenCL ? *cl : *native;
}

inline Rendered render_scene(const Scene& scene, int w, int h, RenderSettings s, On on = On::OpenCL) {
  CompiledScene cs = compile_scene(scene);
  RfCamera cam = make_camera(scene.camera, w, h, scene.filter);
  Rendered r;
  r.film = std::make_unique<MemoryFilm>(w, h);
  s.quiet = true;
  r.stats = render(backend(on), cs, cam, s, *r.film);
  return r;
}

// Mean of a channel-averaged image over a pixel rectangle.
inline double mean_value(const MemoryFilm& f, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = f.width();
  if (y1 < 0) y1 = f.height();
  double acc = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      float3 v = f.value(x, y);
      acc += (v.x + v.y + v.z) / 3.0;
    }
  return acc / (static_cast<double>(x1 - x0) * (y1 - y0));
}

// The mean of the channel-averaged image and its standard error, estimated from the spread of
// the pixel values (pixels are independent estimates).
struct MeanAndError {
  double mean, stderr_;
};
inline MeanAndError image_mean(const MemoryFilm& f) {
  double s = 0, s2 = 0;
  const double n = static_cast<double>(f.width()) * f.height();
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x) {
      float3 v = f.value(x, y);
      double m = (v.x + v.y + v.z) / 3.0;
      s += m, s2 += m * m;
    }
  double mean = s / n, var = std::max(0.0, s2 / n - mean * mean);
  return {mean, std::sqrt(var / n)};
}

}  // namespace rf::test
