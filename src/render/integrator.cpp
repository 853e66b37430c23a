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

// Metropolis light transport over IBPT's primary samples (estimators.md, MLT): PSSMLT mutates
// whole IBPT samples; MMLT also picks one path length and one strategy per state.
class Metropolis final : public Integrator {
 public:
  explicit Metropolis(ChainKind k) : m_kind(k) {}
  const char* name() const override { return m_kind == ChainKind::Pssmlt ? "pssmlt" : "mmlt"; }
  const char* description() const override {
    return m_kind == ChainKind::Pssmlt ? "primary sample space Metropolis light transport"
                                       : "multiplexed Metropolis light transport";
  }
  bool camera_paths() const override { return false; }  // the chains trace their own
  bool light_paths() const override { return false; }
  bool mis() const override { return true; }
  const char* unit() const override { return "mutations"; }
  ChainKind chains() const override { return m_kind; }
  // a step writes the current and the proposed state's records
  uint64_t records_per_sample(int max_depth) const override {
    return m_kind == ChainKind::Pssmlt ? 2 * (1 + static_cast<uint64_t>(max_depth)) : 2;
  }

 private:
  ChainKind m_kind;
};

const PathTracer k_pt;
const LightTracer k_lt;
const InstantBpt k_ibpt;
const Metropolis k_pssmlt(ChainKind::Pssmlt), k_mmlt(ChainKind::Mmlt);

}  // namespace

std::vector<const Integrator*> all_integrators() { return {&k_pt, &k_lt, &k_ibpt, &k_pssmlt, &k_mmlt}; }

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
