#include "render/integrator.h"

namespace rf {
namespace {

// Path tracing: next-event estimation and BSDF sampling combined by MIS (estimators.md, PT).
class PathTracer final : public Integrator {
 public:
  const char* name() const override { return "pt"; }
  const char* description() const override { return "path tracing"; }
  bool camera_paths() const override { return true; }
  bool light_paths() const override { return false; }
};

// Light tracing: light paths connected to the camera at every vertex (estimators.md, LT).
class LightTracer final : public Integrator {
 public:
  const char* name() const override { return "lt"; }
  const char* description() const override { return "light tracing"; }
  bool camera_paths() const override { return false; }
  bool light_paths() const override { return true; }
  const char* unit() const override { return "light paths"; }
};

// Instant BPT: a camera path and a light path per sample, PT's two strategies and LT's one
// weighted against each other (estimators.md, IBPT).
class InstantBpt final : public Integrator {
 public:
  const char* name() const override { return "ibpt"; }
  const char* description() const override { return "instant bidirectional path tracing"; }
  bool camera_paths() const override { return true; }
  bool light_paths() const override { return true; }
  bool mis() const override { return true; }
};

const PathTracer k_pt;
const LightTracer k_lt;
const InstantBpt k_ibpt;

}  // namespace

std::vector<const Integrator*> all_integrators() { return {&k_pt, &k_lt, &k_ibpt}; }

const Integrator* find_integrator(const std::string& name) {
  for (const Integrator* i : all_integrators())
    if (name == i->name()) return i;
  return nullptr;
}

std::string integrator_names() {
  std::string s;
  for (const Integrator* i : all_integrators()) s += std::string(s.empty() ? "" : ", ") + i->name();
  return s;
}

}  // namespace rf
