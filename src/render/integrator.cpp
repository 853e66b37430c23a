#include "render/integrator.h"

#include <stdexcept>

#include "render/markov.h"
#include "shared/rf_types.h"

namespace rf {
namespace {

// The light paths' state between bounces (rf_lt.h), one per sample of a batch.
const char* const kLightPaths = "light paths";

void declare_light_paths(PassSetup& setup) {
  setup.state.push_back({kLightPaths, static_cast<size_t>(setup.batch) * sizeof(RfLightPath)});
}

// Path tracing: next-event estimation and BSDF sampling combined by MIS (estimators.md, PT).
class PathTracer final : public BatchIntegrator {
 public:
  const char* name() const override { return "pt"; }
  const char* description() const override { return "path tracing"; }
  uint64_t paths_per_sample(Estimator e) const override { return e == Estimator::Camera ? 1 : 0; }
  uint64_t records_per_sample(int) const override { return 1; }
  void declare(PassSetup& setup) const override {
    setup.ordered = true;
    setup.passes.push_back({"pt_trace", "pt paths", {}});
  }
  // Figure 3 of the paper: sort, trace whole paths, one record each.
  void run_batch(BatchPasses& p) const override { p.sample_pass(0, Estimator::Camera); }
};

// Light tracing: light paths connected to the camera at every vertex (estimators.md, LT).
class LightTracer final : public BatchIntegrator {
 public:
  const char* name() const override { return "lt"; }
  const char* description() const override { return "light tracing"; }
  const char* unit() const override { return "light paths"; }
  uint64_t paths_per_sample(Estimator e) const override { return e == Estimator::Light ? 1 : 0; }
  uint64_t records_per_sample(int max_depth) const override { return static_cast<uint64_t>(max_depth); }
  void declare(PassSetup& setup) const override {
    declare_light_paths(setup);
    setup.passes.push_back({"lt_start_kernel", "light path start", {kLightPaths}});
    setup.passes.push_back({"lt_bounce_kernel", "light path bounces", {kLightPaths}});
  }
  // Figure 4: one pass per bounce, each bounce's records in their own slot.
  void run_batch(BatchPasses& p) const override { p.bounce_passes(0, 1, Estimator::Light); }
};

// Instant BPT: a camera path and a light path per sample, PT's two strategies and LT's one
// weighted against each other (estimators.md, IBPT).
class InstantBpt final : public BatchIntegrator {
 public:
  const char* name() const override { return "ibpt"; }
  const char* description() const override { return "instant bidirectional path tracing"; }
  bool mis() const override { return true; }
  uint64_t paths_per_sample(Estimator) const override { return 1; }
  uint64_t records_per_sample(int max_depth) const override { return 1 + static_cast<uint64_t>(max_depth); }
  void declare(PassSetup& setup) const override {
    setup.ordered = true;
    setup.passes.push_back({"pt_trace", "ibpt camera paths", {}});
    declare_light_paths(setup);
    setup.passes.push_back({"lt_start_kernel", "light path start", {kLightPaths}});
    setup.passes.push_back({"lt_bounce_kernel", "light path bounces", {kLightPaths}});
  }
  void run_batch(BatchPasses& p) const override {
    p.sample_pass(0, Estimator::Camera);
    p.bounce_passes(1, 2, Estimator::Light);
  }
};

const std::vector<const Integrator*>& registry() {
  static const PathTracer pt;
  static const LightTracer lt;
  static const InstantBpt ibpt;
  static const ChainIntegrator pssmlt(false), mmlt(true);
  static const std::vector<const Integrator*> all{&pt, &lt, &ibpt, &pssmlt, &mmlt};
  return all;
}

}  // namespace

std::vector<const Integrator*> all_integrators() { return registry(); }

const Integrator* find_integrator(const std::string& name) {
  for (const Integrator* i : registry())
    if (name == i->name()) return i;
  return nullptr;
}

const Integrator& integrator_named(const std::string& name, const std::string& flag) {
  const Integrator* i = find_integrator(name);
  if (!i) throw std::invalid_argument(flag + " " + name + ": unknown integrator (available: " + integrator_names() + ")");
  return *i;
}

bool merge_paths_per_sample(const std::string& name, uint64_t out[2]) {
  const Integrator* i = find_integrator(name);
  if (!i || i->chains()) return false;
  out[0] = i->paths_per_sample(Estimator::Camera);
  out[1] = i->paths_per_sample(Estimator::Light);
  return true;
}

std::string integrator_names() {
  std::string s;
  for (const Integrator* i : registry()) s += std::string(s.empty() ? "" : ", ") + i->name();
  return s;
}

}  // namespace rf
