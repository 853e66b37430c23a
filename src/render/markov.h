// markov.h: rendering with Markov chains (PSSMLT, MMLT) through the record stream and film that
// the other integrators use (docs/estimators.md, section "MLT"; the chains' code: rf_mlt.h).
#pragma once
#include "render/integrator.h"
#include "render/render.h"

namespace rf {

// Chains when none are asked for: at most this many, fewer where the staging ring holds fewer.
constexpr uint32_t kDefaultChains = 16384;
// Bootstrap samples when none are asked for: at most this many (pbrt uses 100000), at least
// one per chain, and no more than a quarter of the mutations.
constexpr uint64_t kDefaultBootstrap = uint64_t{1} << 17;
// The most bootstrap items (MMLT: samples x path lengths) a render keeps: 1 GiB of floats.
constexpr uint64_t kMaxBootstrapItems = uint64_t{1} << 28;

// The chains' sizes for these settings, checked before anything runs (std::invalid_argument
// naming the option that cannot work).
struct ChainPlan {
  uint32_t chains = 0, dims = 0, records = 0;
  uint64_t steps = 0, bootstrap = 0;
};
ChainPlan plan_chains(const RenderSettings& s, const Integrator& integ);

// render() for an integrator with chains() != None: a bootstrap pass estimates the
// normalization b and starts the chains by resampling it, then every pass is one step of
// every chain, its records into the film. s.samples counts mutations (rounded up to whole
// steps of every chain).
RenderStats render_chains(Backend& dev, const CompiledScene& scene, const RfCamera& camera, const RenderSettings& s,
                          Film& film, const Integrator& integ);

}  // namespace rf
