// render_options.h: what a user asks of a render, from the command line (app/main.cpp) or from
// Python (python/), and its resolution against the scene file's own choices (its <integrator>,
// <sampler>, <film>) into RenderSettings: one set of rules, defaults and messages for both.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "device/backend.h"
#include "render/multi_device.h"
#include "render/render.h"
#include "scene/scene.h"

namespace rf {

// Every optional field: unset means the scene file's value where it gives one, else rayfilm's
// default (docs/guide/cli.md). Messages name an option as name_of("--spp") says: the command
// line's own spelling unless a caller (Python: "spp") says otherwise.
struct RenderOptions {
  std::optional<std::string> integrator;     // default pt
  std::optional<uint64_t> spp;               // default 16
  std::optional<uint64_t> samples;           // instead of spp: the total over the image
  std::optional<int> width, height;          // both or neither; default the scene's
  std::optional<int> max_depth;              // -1: unlimited; default 6
  std::optional<int> rr_depth;               // default: no Russian roulette
  std::optional<uint32_t> seed;              // default 0
  std::string film = "host";                 // host, device, discard
  std::optional<std::string> transfer;       // auto, copy, map
  std::optional<std::string> image_sampler;  // sobol, random
  bool no_morton = false;
  bool hide_emitters = false;
  int staging = 3;
  std::optional<uint32_t> batch;
  std::optional<float> large_step;    // pssmlt, mmlt
  std::optional<uint64_t> bootstrap;  // pssmlt, mmlt
  std::optional<uint32_t> chains;     // pssmlt, mmlt
  std::string filter;                 // box, tent, gaussian; "": the scene's
  std::optional<double> time_budget;  // seconds; default the scene's timeout, else none
  std::string device;                 // as --device: "" the default, "cpu", "all", "0,cpu", ...
  std::optional<int> threads;         // the native device's threads; default every usable core
  std::function<std::string(const std::string& flag)> name_of;

  std::string name(const std::string& flag) const { return name_of ? name_of(flag) : flag; }
};

struct ResolvedRender {
  RenderSettings settings;  // samples: the whole render's (a part narrows it afterwards)
  int width = 0, height = 0;
  double time_budget = 0;  // seconds; 0: none
};

// Resolves and checks everything that can be checked before any work; throws
// std::invalid_argument with a one-line message naming the option. Sets scene.filter where
// options.filter names one.
ResolvedRender resolve_render(Scene& scene, const RenderOptions& options);

// The devices options.device names, without loading OpenCL for the native device alone, and
// checked against the render (threads for a native device, one device for Markov chains);
// throws std::invalid_argument.
std::vector<DeviceDesc> choose_devices(const RenderOptions& options, const ResolvedRender& render);

// The devices of one render with the scene compiled for each kind of ray engine.
struct DeviceSet {
  std::vector<DeviceDesc> descs;
  std::unique_ptr<CompiledScene> scene;  // for descs.front()'s kind
  std::unique_ptr<CompiledScene> other;  // for the other kind, where the list has both
  std::vector<std::unique_ptr<Backend>> backends;
  std::vector<DeviceJob> jobs;

  size_t natives() const;
  // Opens every device; native devices named more than once share the cores unless
  // `threads` (> 0) says how many each takes.
  void open(int threads);
  std::string names() const;  // of the open devices, for messages and metadata
};
DeviceSet compile_for_devices(const Scene& scene, std::vector<DeviceDesc> descs);

// What the image of a render depends on (scene content hash, integrator, size, depths, seed,
// sampler choices; the Markov chains' parameters): kept in checkpoints and compared on resume,
// written into a mergeable EXR's header (rayfilm merge compares it), and kept by Python films
// that renders continue.
std::vector<std::pair<std::string, std::string>> render_identity(const Scene& scene, const DeviceSet& devices,
                                                                 const RfCamera& camera, const RenderSettings& s,
                                                                 int width, int height);

// The records a render could not add (not finite, outside the image): "" when none, else a
// warning line; throws std::runtime_error when it lost every record (no image to give).
std::string dropped_records_warning(const RenderStats& st, FilmMode film);

}  // namespace rf
