// markov.h: rendering with Markov chains (PSSMLT, MMLT) through the record stream and film that
// the other integrators use (docs/estimators.md, section "MLT"; the chains' code: rf_mlt.h).
#pragma once
#include <string>
#include <vector>

#include "render/integrator.h"
#include "render/render.h"
#include "shared/rf_mlt.h"

namespace rf {

// Chains when none are asked for. A GPU needs many in flight: at most kDefaultChains, fewer
// where the staging ring holds fewer. A CPU device runs kChainsPerCore per core, each for
// longer (docs/estimators.md, "MLT": a chain's first steps are its most correlated ones).
constexpr uint32_t kDefaultChains = 16384;
constexpr uint32_t kChainsPerCore = 64;
// A pass runs several steps of every chain when the chains are few, up to this many mutations
// (so that a pass is long against its start-up), as far as one staging slot holds.
constexpr uint64_t kPassMutations = 16384;
// Bootstrap items evaluated in one pass, at most (at least one per chain).
constexpr uint32_t kBootstrapBatch = 8192;
// Bootstrap items when none are asked for (PSSMLT: samples; MMLT: samples x path lengths): at
// most this many (pbrt uses 100000), at least one per chain, at most an eighth of the mutations.
constexpr uint64_t kDefaultBootstrap = uint64_t{1} << 17;
// The most bootstrap items (MMLT: samples x path lengths) a render keeps: 1 GiB of floats.
constexpr uint64_t kMaxBootstrapItems = uint64_t{1} << 28;

// The chains' sizes for these settings, checked before anything runs (std::invalid_argument
// naming the option that cannot work).
struct ChainPlan {
  uint32_t chains = 0, dims = 0, records = 0;
  uint32_t steps_per_pass = 1;  // steps of every chain in one pass
  uint64_t steps = 0, bootstrap = 0;
};
// Metropolis light transport over IBPT's primary samples (estimators.md, MLT): PSSMLT mutates
// whole IBPT samples; MMLT also picks one path length and one strategy per state. render():
// a bootstrap pass estimates the normalization b and starts the chains by resampling it, then
// every pass is steps_per_pass steps of every chain, its records into the film. s.samples
// counts mutations (rounded up to whole steps of every chain).
class ChainIntegrator final : public Integrator {
 public:
  explicit ChainIntegrator(bool mmlt) : m_mmlt(mmlt) {}
  const char* name() const override { return m_mmlt ? "mmlt" : "pssmlt"; }
  const char* description() const override {
    return m_mmlt ? "multiplexed Metropolis light transport" : "primary sample space Metropolis light transport";
  }
  const char* unit() const override { return "mutations"; }
  bool mis() const override { return true; }
  bool chains() const override { return true; }
  // a mutation is a camera sample of the film (the chains trace their own light paths)
  uint64_t paths_per_sample(Estimator e) const override { return e == Estimator::Camera ? 1 : 0; }
  // a step writes the current and the proposed state's records
  uint64_t records_per_sample(int max_depth) const override {
    return 2 * static_cast<uint64_t>(mlt_state_records(m_mmlt ? 1 : 0, max_depth));
  }
  bool mmlt() const { return m_mmlt; }
  RenderStats render(RenderContext& ctx) const override;  // markov.cpp

 private:
  bool m_mmlt;
};

// `device`, where known, chooses the default number of chains (nullptr: as for a GPU).
ChainPlan plan_chains(const RenderSettings& s, const ChainIntegrator& integ, const DeviceDesc* device = nullptr);

// MMLT: the chains at each path length k (equation MLT.5), from the bootstrap's b_k: in
// proportion to b_k, with at least half of an even share for every length with b_k > 0 (the
// lengths that light little of the image are not left to one or two chains), summing to
// `chains`. The record weights (MLT.3) take whatever n_k are chosen.
std::vector<uint32_t> share_chains(const std::vector<double>& bk, uint32_t chains);

}  // namespace rf
