// integrator.h: an integrator is an object end to end: it names itself, says what a sample
// counts as, declares the state and passes it runs on a device, and renders (render()).
// Integrators of independent samples share one driver (BatchIntegrator, render/render.cpp),
// the Markov chains another (ChainIntegrator, render/markov.h). docs/estimators.md gives the
// estimators; docs/devices.md what a device runs of them. A new integrator is a class and one
// registry entry in integrator.cpp, its passes' kernels (src/kernels/) and their native
// counterparts (device/native_passes.cpp).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "device/backend.h"
#include "film/film.h"

namespace rf {

struct RenderSettings;
struct RenderStats;

// One render on one device: the scene compiled for it, the camera, the settings, the film it
// adds to, and what it is doing (a failing device's error names it).
struct RenderContext {
  Backend& dev;
  const CompiledScene& scene;
  const RfCamera& camera;
  const RenderSettings& s;
  Film& film;
  std::string& step;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* name() const = 0;
  virtual const char* description() const = 0;
  // What progress counts: "samples", "light paths" or "mutations".
  virtual const char* unit() const { return "samples"; }
  // 1: each strategy weighted against all others by MIS (IBPT, the chains' IBPT samples);
  // 0: each estimator alone.
  virtual bool mis() const { return false; }
  // The paths of estimator `e` one sample adds to the film's count (a film of several renders
  // of it holds samples x this). The film scales every record by one count, the camera
  // paths' where there are any: one film holds one kind of path, or IBPT's camera and light
  // path per sample, whose MIS weights sum to one (docs/design.md, equation D1).
  virtual uint64_t paths_per_sample(Estimator e) const = 0;
  // Whether its samples are the states of Markov chains: they run on one device, are not
  // split into parts or ranks, and resume from the chains' own state (render/markov.h).
  virtual bool chains() const { return false; }
  // The most records one sample writes (the out-of-core film's disk budget).
  virtual uint64_t records_per_sample(int max_depth) const = 0;
  // Renders ctx.s.samples samples into ctx.film (adds to what it holds), or as many as run
  // before ctx.s.stop says to stop. Throws std::invalid_argument for settings it cannot run.
  virtual RenderStats render(RenderContext& ctx) const = 0;
};

// What a batch integrator launches for one batch of sample indices (the batch driver runs it
// on the device and the record pipeline).
class BatchPasses {
 public:
  virtual ~BatchPasses() = default;
  // Pass `pass` over the batch, one record per sample (camera paths: in the Morton order of
  // their pixels unless the render is asked not to sort).
  virtual void sample_pass(int pass, Estimator est) = 0;
  // Pass `start`, then pass `bounce` again and again, until max depth or no sample is alive,
  // at most one record per sample per pass (light paths, one bounce each).
  virtual void bounce_passes(int start, int bounce, Estimator est) = 0;
};

// Integrators whose samples are independent, rendered in batches over index ranges.
class BatchIntegrator : public Integrator {
 public:
  // Adds its state buffers (sized for setup.batch samples) and passes to `setup`, and sets
  // setup.ordered where a pass wants its samples in Morton order.
  virtual void declare(PassSetup& setup) const = 0;
  // The passes of one batch, in order (indices into the passes it declared).
  virtual void run_batch(BatchPasses& passes) const = 0;
  RenderStats render(RenderContext& ctx) const override;  // render/render.cpp
};

// The integrator of this name; throws std::invalid_argument naming `flag` and the list for
// any other name.
const Integrator& integrator_named(const std::string& name, const std::string& flag = "--integrator");
// nullptr for a name that is none of them.
const Integrator* find_integrator(const std::string& name);
std::vector<const Integrator*> all_integrators();
// "pt, lt, ibpt", for messages.
std::string integrator_names();
// film/film_file.h's PathsPerSample: the counts one sample of `name` adds (camera, light);
// false unless it is an integrator whose films merge (not Markov chains).
bool merge_paths_per_sample(const std::string& name, uint64_t out[2]);

}  // namespace rf
