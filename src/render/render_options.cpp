// render_options.cpp: resolving a render's options against the scene (render_options.h).
#include "render/render_options.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "device/native_backend.h"
#include "render/checkpoint.h"
#include "render/integrator.h"
#include "render/markov.h"
#include "util/cpus.h"

namespace rf {

ResolvedRender resolve_render(Scene& scene, const RenderOptions& o) {
  auto bad = [&](const std::string& msg) { throw std::invalid_argument(msg); };
  const RenderHints& hint = scene.hints;
  ResolvedRender out;
  RenderSettings& s = out.settings;
  // The scene file's integrator, depth, seed and sample count, unless the options say otherwise.
  const std::string integrator = o.integrator ? *o.integrator : hint.integrator.empty() ? "pt" : hint.integrator;
  const Integrator* chosen = &integrator_named(integrator, o.name("--integrator"));
  const bool chains = chosen->chains();
  if (chains || chosen->paths_per_sample(Estimator::Camera) == 0) {
    // Light paths never sample the image plane, Markov chains choose their own image positions:
    // the camera-sample options cannot apply.
    const char* why = chains ? " (Markov chains choose their image positions)" : " (no camera samples)";
    if (o.no_morton)
      bad(o.name("--no-morton") + " does not apply to " + o.name("--integrator") + " " + integrator + why);
    if (o.image_sampler)
      bad(o.name("--image-sampler") + " does not apply to " + o.name("--integrator") + " " + integrator + why);
  }
  if (o.width.has_value() != o.height.has_value()) bad(o.name("--res") + ": give both the width and the height");
  out.width = o.width ? *o.width : scene.default_width;
  out.height = o.height ? *o.height : scene.default_height;
  if (out.width < 1 || out.height < 1 || out.width > RF_MAX_IMAGE_DIM || out.height > RF_MAX_IMAGE_DIM)
    bad(o.name("--res") + " " + std::to_string(out.width) + "x" + std::to_string(out.height) +
        ": width and height must be between 1 and 65535 (the record format's 16-bit coordinates)");
  if (o.spp && o.samples) bad("give " + o.name("--spp") + " or " + o.name("--samples") + ", not both");
  if (o.spp && *o.spp == 0) bad(o.name("--spp") + " must be at least 1");
  if (o.samples && *o.samples == 0) bad(o.name("--samples") + " must be at least 1");
  const uint64_t spp = o.spp ? *o.spp : (hint.spp ? hint.spp : 16);
  uint64_t samples = o.samples ? *o.samples : 0;
  if (!o.samples &&
      __builtin_mul_overflow(spp, static_cast<uint64_t>(out.width) * static_cast<uint64_t>(out.height), &samples))
    bad(o.name("--spp") + " " + std::to_string(spp) + " at " + std::to_string(out.width) + "x" +
        std::to_string(out.height) + ": more samples than a 64-bit count holds");
  int max_depth = o.max_depth ? *o.max_depth : (hint.max_depth != 0 ? hint.max_depth : 6);
  if (max_depth == -1) max_depth = kUnlimitedDepth;
  if (max_depth < 1) bad(o.name("--max-depth") + " must be at least 1, or -1 (unlimited)");
  const int rr_depth = o.rr_depth ? *o.rr_depth : hint.rr_depth;
  s.integrator = chosen;
  s.samples = samples;
  s.max_depth = max_depth;
  s.rr_depth = rr_depth < 0 ? (1 << 30) : rr_depth;
  s.seed = o.seed ? *o.seed : (hint.has_seed ? hint.seed : 0);
  static const std::map<std::string, FilmMode> films = {
      {"host", FilmMode::Host}, {"device", FilmMode::Device}, {"discard", FilmMode::Discard}};
  static const std::map<std::string, TransferMode> transfers = {
      {"auto", TransferMode::Auto}, {"copy", TransferMode::Copy}, {"map", TransferMode::Map}};
  if (!films.count(o.film)) bad(o.name("--film") + " " + o.film + ": expected host, device or discard");
  const std::string transfer = o.transfer ? *o.transfer : "auto";
  if (!transfers.count(transfer)) bad(o.name("--transfer") + " " + transfer + ": expected auto, copy or map");
  const std::string sampler = o.image_sampler ? *o.image_sampler : "sobol";
  if (sampler != "sobol" && sampler != "random")
    bad(o.name("--image-sampler") + " " + sampler + ": expected sobol or random");
  s.film = films.at(o.film);
  s.transfer = transfers.at(transfer);
  s.random_image = sampler == "random";
  s.morton = !o.no_morton;
  if (o.staging < 1 || o.staging > 8) bad(o.name("--staging-buffers") + " must be between 1 and 8");
  s.staging_buffers = o.staging;
  if (o.batch && *o.batch == 0) bad(o.name("--batch") + " must be at least 1");
  s.batch = o.batch ? *o.batch : 0;
  s.hide_emitters = o.hide_emitters || hint.hide_emitters;
  // Markov chains: the options, else the scene file's <integrator type="pssmlt|mmlt">.
  for (const char* f : {"--large-step", "--bootstrap-samples", "--chains"}) {
    const bool given = f[2] == 'l'   ? o.large_step.has_value()
                       : f[2] == 'b' ? o.bootstrap.has_value()
                                     : o.chains.has_value();
    if (given && !chains) bad(o.name(f) + " applies to " + o.name("--integrator") + " pssmlt and mmlt (Markov chains)");
  }
  if (o.bootstrap && *o.bootstrap == 0) bad(o.name("--bootstrap-samples") + " must be at least 1");
  if (o.chains && *o.chains == 0) bad(o.name("--chains") + " must be at least 1");
  s.large_step = o.large_step ? *o.large_step : (hint.large_step < 0 ? 0.3f : hint.large_step);
  s.bootstrap = o.bootstrap ? *o.bootstrap : hint.bootstrap;
  s.chains = o.chains ? *o.chains : hint.chains;
  if (auto* c = dynamic_cast<const ChainIntegrator*>(chosen)) plan_chains(s, *c);  // throws for sizes that cannot work
  if (!o.filter.empty()) {
    static const std::map<std::string, FilterType> filters = {
        {"box", FilterType::Box}, {"tent", FilterType::Tent}, {"gaussian", FilterType::Gaussian}};
    auto it = filters.find(o.filter);
    if (it == filters.end()) bad(o.name("--filter") + " " + o.filter + ": expected box, tent or gaussian");
    FilterDesc f;  // Mitsuba's default parameters
    f.type = it->second;
    f.radius = f.type == FilterType::Box ? 0.5f : (f.type == FilterType::Tent ? 1.0f : 2.0f);
    f.stddev = 0.5f;
    f.sample_border = scene.filter.sample_border;
    scene.filter = f;
  }
  if (o.time_budget && !(*o.time_budget > 0)) bad(o.name("--time") + ": the duration must be more than 0");
  out.time_budget = o.time_budget ? *o.time_budget : hint.time_limit;
  return out;
}

std::vector<DeviceDesc> choose_devices(const RenderOptions& o, const ResolvedRender& rr) {
  // The native device needs no OpenCL: enumerating the platforms loads their compilers (about
  // 1 s for PoCL here), which a native render does not pay.
  const std::vector<DeviceDesc> devices = o.device == "cpu" || o.device == "native"
                                              ? std::vector<DeviceDesc>{describe_native_device()}
                                              : list_all_devices();
  // Several devices (--device all, --device 0,cpu) share one queue of sample indices.
  std::vector<DeviceDesc> descs = select_device_descs(devices, o.device, o.name("--device"));
  const size_t natives = static_cast<size_t>(
      std::count_if(descs.begin(), descs.end(), [](const DeviceDesc& d) { return d.kind == "native"; }));
  if (o.threads && (*o.threads < 1 || *o.threads > 4096))
    throw std::invalid_argument(o.name("--threads") + " must be between 1 and 4096");
  if (o.threads && natives == 0)
    throw std::invalid_argument(o.name("--threads") + " applies to the native CPU device (" + o.name("--device") +
                                " cpu), not to " + descs.front().name);
  if (natives == descs.size() && o.transfer)
    throw std::invalid_argument(o.name("--transfer") +
                                " applies to OpenCL devices: the native device writes records in host memory");
  if (descs.size() > 1 && rr.settings.integrator->chains())
    throw std::invalid_argument(o.name("--device") + " " + o.device + ": Markov chains (" +
                                rr.settings.integrator->name() + ") run on one device");
  return descs;
}

DeviceSet compile_for_devices(const Scene& scene, std::vector<DeviceDesc> descs) {
  DeviceSet d;
  d.descs = std::move(descs);
  const bool first = d.descs.front().own_ray_engine;
  d.scene = std::make_unique<CompiledScene>(compile_scene(scene, !first));
  for (const DeviceDesc& x : d.descs)
    if (x.own_ray_engine != first && !d.other)
      d.other = std::make_unique<CompiledScene>(compile_scene(scene, !x.own_ray_engine));
  return d;
}

size_t DeviceSet::natives() const {
  return static_cast<size_t>(
      std::count_if(descs.begin(), descs.end(), [](const DeviceDesc& d) { return d.kind == "native"; }));
}

void DeviceSet::open(int threads) {
  const size_t n = natives();
  const int native_threads = threads > 0 ? threads : (n > 1 ? std::max(1, usable_cpus() / static_cast<int>(n)) : 0);
  const bool first = descs.front().own_ray_engine;
  for (const DeviceDesc& x : descs) {
    backends.push_back(open_backend(x, x.kind == "native" ? native_threads : 0));
    jobs.push_back({backends.back().get(), x.own_ray_engine == first ? scene.get() : other.get()});
  }
}

std::string DeviceSet::names() const {
  std::string out;
  for (const auto& b : backends) out += (out.empty() ? "" : ", ") + b->desc().name;
  return out;
}

std::vector<std::pair<std::string, std::string>> render_identity(const Scene& scene, const DeviceSet& devices,
                                                                 const RfCamera& camera, const RenderSettings& s,
                                                                 int width, int height) {
  // The hash is of the scene as rayfilm's own BVH compiles it, whichever device renders.
  const CompiledScene& cs = devices.descs.front().own_ray_engine ? *devices.scene
                            : devices.other                      ? *devices.other
                                                                 : compile_scene(scene, false);
  std::vector<std::pair<std::string, std::string>> id = {
      {"scene", scene_hash(cs, camera)},          {"integrator", s.integrator->name()},
      {"width", std::to_string(width)},           {"height", std::to_string(height)},
      {"max_depth", std::to_string(s.max_depth)}, {"rr_depth", std::to_string(s.rr_depth)},
      {"seed", std::to_string(s.seed)},           {"image_sampler", s.random_image ? "random" : "sobol"},
      {"morton", s.morton ? "on" : "off"},        {"hide_emitters", s.hide_emitters ? "on" : "off"}};
  if (s.integrator->chains()) {
    char exact[64];  // the float exactly, as %a writes it
    std::snprintf(exact, sizeof exact, "%a", static_cast<double>(s.large_step));
    id.insert(id.end(), {{"large_step", exact}, {"bootstrap", std::to_string(s.bootstrap)}});
  }
  return id;
}

std::string dropped_records_warning(const RenderStats& st, FilmMode film) {
  const ContributeStats& fs = st.pipeline.film;
  const uint64_t dropped = fs.rejected_coords + fs.rejected_nonfinite;
  if (dropped == 0) return "";
  if (fs.added == 0 && film != FilmMode::Discard)
    throw std::runtime_error("every record was dropped (" + std::to_string(fs.rejected_nonfinite) + " not finite, " +
                             std::to_string(fs.rejected_coords) + " outside the image): no image written");
  return std::to_string(dropped) + " records dropped (" + std::to_string(fs.rejected_nonfinite) + " not finite, " +
         std::to_string(fs.rejected_coords) + " outside the image)";
}

}  // namespace rf
