// integrator.h: the integrators as render() runs them: which paths they trace, how their
// strategies are weighted, what a sample counts as (docs/estimators.md gives the estimators).
// A new integrator is one entry here; a new device implements the passes (device/backend.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rf {

// What an integrator asks of a device for one batch of sample indices (render.cpp runs it
// on a Backend and the record pipeline).
class BatchPasses {
 public:
  virtual ~BatchPasses() = default;
  // One camera path per sample, one record each.
  virtual void camera_paths() = 0;
  // One light path per sample, bounce after bounce until max depth or no path is alive, at
  // most one record per path per bounce.
  virtual void light_paths() = 0;
};

// Integrators whose samples are the states of Markov chains (render/markov.cpp).
enum class ChainKind { None, Pssmlt, Mmlt };

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* name() const = 0;
  virtual const char* description() const = 0;
  // The estimators it feeds: camera paths (the film's camera count) and light paths (its
  // light count); the film normalizes each by its own count (film/film.h).
  virtual bool camera_paths() const = 0;
  virtual bool light_paths() const = 0;
  // 1: each strategy weighted against all others by MIS (IBPT); 0: each estimator alone.
  virtual bool mis() const { return false; }
  // What progress counts: "samples", "light paths" or "mutations".
  virtual const char* unit() const { return "samples"; }
  // None: independent samples over index ranges (run_batch); else Markov chains, rendered by
  // render_chains (render/markov.h) instead of run_batch.
  virtual ChainKind chains() const { return ChainKind::None; }
  // The most records one sample writes (the out-of-core film's disk budget).
  virtual uint64_t records_per_sample(int max_depth) const {
    return (camera_paths() ? 1u : 0u) + (light_paths() ? static_cast<uint64_t>(max_depth) : 0u);
  }
  // The passes of one batch, in order.
  virtual void run_batch(BatchPasses& passes) const {
    if (camera_paths()) passes.camera_paths();
    if (light_paths()) passes.light_paths();
  }
};

// nullptr for a name that is none of them.
const Integrator* find_integrator(const std::string& name);
std::vector<const Integrator*> all_integrators();
// "pt, lt, ibpt", for messages.
std::string integrator_names();

}  // namespace rf
