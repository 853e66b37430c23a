#include "render/markov.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "shared/rf_mlt.h"
#include "util/progress.h"

namespace rf {

std::vector<uint32_t> share_chains(const std::vector<double>& bk, uint32_t chains) {
  // Equation MLT.5: n_k in proportion to max(b_k / b, 1 / (2 P)) over the P lengths with b_k > 0,
  // rounded by largest remainder; every such length gets a chain while there are enough.
  const size_t L = bk.size();
  double b = 0;
  size_t positive = 0;
  for (double v : bk) b += v, positive += v > 0 ? 1 : 0;
  std::vector<uint32_t> nk(L, 0);
  if (positive == 0 || chains == 0) return nk;
  std::vector<double> w(L, 0.0);
  double wsum = 0;
  for (size_t k = 0; k < L; ++k)
    if (bk[k] > 0) wsum += w[k] = std::max(bk[k] / b, 0.5 / static_cast<double>(positive));
  std::vector<std::pair<double, size_t>> rest;
  uint32_t given = 0;
  for (size_t k = 0; k < L; ++k) {
    if (w[k] == 0) continue;
    const double want = chains * w[k] / wsum;
    nk[k] = static_cast<uint32_t>(want);
    given += nk[k];
    rest.push_back({want - nk[k] + (nk[k] == 0 ? 1.0 : 0.0), k});  // empty lengths first
  }
  std::sort(rest.begin(), rest.end(), [](const auto& a, const auto& c) { return a.first > c.first; });
  for (size_t j = 0; given < chains; j = (j + 1) % rest.size(), ++given) nk[rest[j].second] += 1;
  return nk;
}

ChainPlan plan_chains(const RenderSettings& s, const ChainIntegrator& integ, const DeviceDesc* device) {
  const bool mmlt = integ.mmlt();
  const std::string opt = std::string("--integrator ") + integ.name();
  if (s.max_depth > RF_MLT_MAX_DEPTH)
    throw std::invalid_argument(opt + ": --max-depth must be at most " + std::to_string(RF_MLT_MAX_DEPTH) +
                                " (a chain's state is sized by its path length; -1, unlimited, is not possible)");
  if (s.batch != 0)
    throw std::invalid_argument("--batch does not apply to " + opt + " (a pass is one step of every chain: --chains)");
  if (!(s.large_step >= 0.0f && s.large_step <= 1.0f))
    throw std::invalid_argument("--large-step must be between 0 and 1");
  ChainPlan p;
  p.records = mlt_state_records(mmlt ? 1 : 0, s.max_depth);
  p.dims = mlt_dims(s.max_depth);
  // each step writes the current and the proposed state's records, into one staging slot
  const uint64_t slot_bytes_per_chain = 2ull * p.records * sizeof(float4);
  const uint64_t slot_bytes = kMaxStagingBytes / static_cast<uint64_t>(s.staging_buffers);
  const uint64_t max_chains = slot_bytes / slot_bytes_per_chain;
  if (s.chains > 0) {
    if (s.chains > max_chains)
      throw std::invalid_argument("--chains " + std::to_string(s.chains) + ": with " +
                                  std::to_string(s.staging_buffers) + " staging buffers at most " +
                                  std::to_string(max_chains) + " chains fit the 16 MiB staging limit (a step writes " +
                                  std::to_string(2 * p.records) + " records per chain)");
    p.chains = s.chains;
  } else {
    const bool cpu = device && !device->is_gpu;
    const uint32_t wanted = cpu ? kChainsPerCore * std::max(1u, device->compute_units) : kDefaultChains;
    p.chains = static_cast<uint32_t>(std::min<uint64_t>(wanted, pow2_floor(max_chains)));
  }
  if (s.samples < p.chains) p.chains = static_cast<uint32_t>(std::max<uint64_t>(1, s.samples));
  // MMLT runs chains at every path length (share_chains): a length without one would be missing
  // from the image
  if (mmlt && p.chains < static_cast<uint32_t>(s.max_depth)) {
    if (s.chains > 0)
      throw std::invalid_argument("--chains " + std::to_string(s.chains) + ": " + opt + " needs at least one chain " +
                                  "per path length, " + std::to_string(s.max_depth) + " at --max-depth " +
                                  std::to_string(s.max_depth));
    p.chains = static_cast<uint32_t>(s.max_depth);
  }
  p.steps = (s.samples + p.chains - 1) / p.chains;
  const uint64_t by_slot = slot_bytes / (slot_bytes_per_chain * p.chains);
  p.steps_per_pass = static_cast<uint32_t>(
      std::clamp<uint64_t>(std::min<uint64_t>({kPassMutations / p.chains, by_slot, p.steps}), 1, UINT32_MAX));
  if (p.steps > UINT32_MAX)  // the chains' acceptance counters are 32-bit
    throw std::invalid_argument("--samples " + std::to_string(s.samples) + ": more than 2^32 steps per chain for " +
                                std::to_string(p.chains) + " chains (use more --chains)");
  const uint64_t lengths = mmlt ? static_cast<uint64_t>(s.max_depth) : 1;
  if (s.bootstrap > 0) {
    p.bootstrap = s.bootstrap;
  } else {
    const uint64_t items = std::max<uint64_t>(p.chains, std::min(kDefaultBootstrap, s.samples / 8));
    p.bootstrap = (items + lengths - 1) / lengths;
  }
  // the bootstrap's contributions are kept on the host to start the chains from (4 bytes each)
  if (p.bootstrap > kMaxBootstrapItems / lengths)
    throw std::invalid_argument("--bootstrap-samples " + std::to_string(p.bootstrap) + ": at most " +
                                std::to_string(kMaxBootstrapItems / lengths) + " for " + opt + " at depth " +
                                std::to_string(s.max_depth));
  return p;
}

RenderStats ChainIntegrator::render(RenderContext& ctx) const {
  Backend& dev = ctx.dev;
  const RenderSettings& s = ctx.s;
  std::string& at = ctx.step;
  const bool mmlt = m_mmlt;
  const ChainPlan plan = plan_chains(s, *this, &dev.desc());
  RenderStats st;
  auto t0 = std::chrono::steady_clock::now();
  const uint32_t per_pass = plan.chains * plan.steps_per_pass * 2 * plan.records;  // records of one pass
  st.batch = per_pass;

  const ChainSizes sizes{plan.chains, plan.dims, plan.records, std::max(plan.chains, kBootstrapBatch)};
  PassSetup setup = pass_setup(s, per_pass);
  setup.state = chain_state_buffers(sizes);
  setup.passes = chain_passes(mmlt);
  dev.begin(ctx.scene, ctx.camera, setup);
  RecordPipeline pipe(dev, s.staging_buffers, s.film, &ctx.film);
  RfBatchParams bp = batch_params(ctx.scene, s);
  RfChainParams cp{};
  cp.chains = plan.chains;
  cp.dims = plan.dims;
  cp.records = plan.records;
  cp.mmlt = mmlt ? 1 : 0;
  cp.large_step = s.large_step;
  cp.index_base = RF_MLT_BOOTSTRAP_INDEX_BASE;
  // A launch of one of chain_passes(), with the parameters as they stand.
  auto launch = [&](int pass, uint32_t items) {
    Launch l;
    l.pass = pass;
    l.items = items;
    l.bp = bp;
    l.cp = cp;
    return l;
  };
  auto t_loop = std::chrono::steady_clock::now();
  st.setup_seconds = seconds_since(t0);

  const ResumeState* rs = s.resume;
  if (rs && (rs->chains != plan.chains || rs->steps_per_pass != plan.steps_per_pass || rs->steps > plan.steps ||
             rs->stats.bootstrap != plan.bootstrap))
    throw std::invalid_argument("the chains to resume (" + std::to_string(rs->chains) + " chains, " +
                                std::to_string(rs->steps_per_pass) + " steps per pass, " +
                                std::to_string(rs->stats.bootstrap) + " bootstrap samples) are not this render's (" +
                                std::to_string(plan.chains) + ", " + std::to_string(plan.steps_per_pass) + ", " +
                                std::to_string(plan.bootstrap) + ")");
  ChainStats& cs = st.chains;
  cs.chains = plan.chains;
  cs.bootstrap = plan.bootstrap;
  cs.every_length = mmlt;
  double b = 0;
  uint64_t steps_done = 0;
  if (rs) {
    // A resumed render: the bootstrap's results and the chains' state as the checkpoint saved
    // them, the film holding their records so far.
    b = rs->stats.b;
    cs.b = b;
    cs.b_stderr = rs->stats.b_stderr;
    cs.bootstrap_seconds = rs->stats.bootstrap_seconds;
    cp.b = rs->params.b;
    std::copy(std::begin(rs->params.scale), std::end(rs->params.scale), std::begin(cp.scale));
    std::copy(std::begin(rs->params.large_density), std::end(rs->params.large_density), std::begin(cp.large_density));
    steps_done = rs->steps;
    at = "restoring the chains' state";
    write_chain_snapshot(dev, sizes, rs->chain_state);
  } else {
    // The bootstrap (equation MLT.4): I of independent IBPT samples (MMLT: of each sample at
    // every path length), in passes of at most setup.bootstrap_batch items.
    const uint64_t lengths = mmlt ? static_cast<uint64_t>(s.max_depth) : 1;
    const uint64_t items = plan.bootstrap * lengths;
    std::vector<float> values(items);
    for (uint64_t first = 0; first < items; first += sizes.bootstrap_batch) {
      if (s.stop && s.stop()) {
        st.stopped = true;  // no chain starts: the film stays empty
        break;
      }
      bp.index_base = first;
      cp.count = static_cast<uint32_t>(std::min<uint64_t>(sizes.bootstrap_batch, items - first));
      at = "the bootstrap (items " + std::to_string(first) + " to " + std::to_string(first + cp.count - 1) + ")";
      dev.launch(launch(kChainBootstrap, cp.count));
      read_bootstrap_values(dev, cp.count, values.data() + first);
    }
    double sum = 0, sum2 = 0;
    for (uint64_t i = 0; i < plan.bootstrap; ++i) {
      double v = 0;
      for (uint64_t k = 0; k < lengths; ++k) v += values[i * lengths + k];
      sum += v, sum2 += v * v;
    }
    const double n = static_cast<double>(plan.bootstrap);
    b = st.stopped ? 0.0 : sum / n;  // stopped: the bootstrap is incomplete and unused
    cs.b = b;
    cs.b_stderr = n > 1 && b > 0 ? std::sqrt(std::max(0.0, (sum2 / n - b * b) / (n - 1))) : 0.0;
    cs.bootstrap_seconds = seconds_since(t_loop);
    if (b > 0 && !st.stopped) {
      // The chains start where the bootstrap found light, each at an item drawn in proportion
      // to its I (systematic resampling): their states are distributed as I already, so no
      // burn-in is needed or thrown away. MMLT first shares the chains out among the path
      // lengths (equation MLT.5), then resamples each length's items for its chains.
      std::vector<uint64_t> start;
      std::vector<int32_t> depth;
      std::vector<double> bk(static_cast<size_t>(lengths), 0.0);
      for (uint64_t i = 0; i < items; ++i) bk[i % lengths] += values[i] / n;
      const std::vector<uint32_t> nk = mmlt ? share_chains(bk, plan.chains) : std::vector<uint32_t>{plan.chains};
      double u0 = u32_to_unit_float(hash_combine(s.seed, 0x5253u));
      for (uint64_t k = 0; k < lengths; ++k) {
        if (nk[k] == 0) continue;
        const double step = bk[k] * n / nk[k];  // the sum of length k's items over its chains
        double u = step * u0, cdf = 0;
        uint64_t i = 0;  // item k + i * lengths
        for (uint32_t c = 0; c < nk[k]; ++c, u += step) {
          while (i + 1 < plan.bootstrap && cdf + values[i * lengths + k] <= u) cdf += values[(i++) * lengths + k];
          start.push_back(cp.index_base + i);
          depth.push_back(mmlt ? static_cast<int32_t>(k) + 1 : 0);
        }
      }
      cp.b = static_cast<float>(b);
      // The record weights of equation MLT.3, per path length: the chains at length k sample
      // n_k / C I / b_k, their large steps n_k / C large_step (uniform u).
      for (uint64_t k = 0; k < lengths; ++k) {
        const size_t at = mmlt ? k + 1 : 0;
        cp.scale[at] = nk[k] ? static_cast<float>(plan.chains * bk[k] / nk[k]) : 0.0f;
        cp.large_density[at] = static_cast<float>(s.large_step * bk[k]);
      }
      cp.count = plan.chains;
      at = "starting the chains";
      write_chain_starts(dev, sizes, start.data(), depth.data());
      dev.launch(launch(kChainStart, plan.chains));
    }
  }

  if (b > 0 && !st.stopped) {
    cp.count = plan.chains;
    // A checkpoint: every record of the passes done in the film, then the film, the chains'
    // state and the bootstrap's results (a render whose bootstrap found nothing has none:
    // its image is black and complete).
    auto save = [&](uint64_t steps) {
      auto tc = std::chrono::steady_clock::now();
      at = "a checkpoint after " + std::to_string(steps) + " steps of every chain";
      pipe.drain();
      ResumeState r;
      r.done = steps * plan.chains;
      r.chains = plan.chains;
      r.steps_per_pass = plan.steps_per_pass;
      r.steps = steps;
      r.params = cp;
      r.stats = cs;
      r.chain_state = read_chain_snapshot(dev, sizes);
      s.checkpoint(r);
      st.checkpoints += 1;
      st.checkpoint_seconds += seconds_since(tc);
    };
    // Passes of steps_per_pass steps of every chain (the last one the rest).
    Progress progress(plan.steps * plan.chains, unit(), s.quiet);
    progress.start_from(steps_done * plan.chains);
    const uint64_t first_step = steps_done;
    uint64_t reported = 0;  // mutations added to *s.completed
    auto report = [&] {
      if (!s.completed) return;
      const uint64_t now = pipe.paths_completed();
      s.completed->fetch_add(now - reported);
      reported = now;
    };
    for (uint64_t t = first_step; t < plan.steps; t += plan.steps_per_pass) {
      if ((s.stop && s.stop()) || (s.out_of_time && t > first_step && s.out_of_time())) {
        st.stopped = true;
        break;
      }
      if (s.checkpoint && s.checkpoint_due && t > first_step && s.checkpoint_due()) save(t);
      cp.step = t;
      cp.steps = static_cast<uint32_t>(std::min<uint64_t>(plan.steps_per_pass, plan.steps - t));
      at = "pass " + std::to_string(st.batches + 1) + " (steps " + std::to_string(t) + " to " +
           std::to_string(t + cp.steps - 1) + " of every chain)";
      Launch l = launch(kChainStep, plan.chains);
      l.slot = pipe.acquire();
      l.records = plan.chains * cp.steps * 2 * plan.records;
      l.item_samples = cp.steps;
      l.spread = true;
      dev.launch(l);
      pipe.submit(l.slot, l.records, Estimator::Camera, static_cast<uint64_t>(plan.chains) * cp.steps);
      st.batches += 1;
      steps_done += cp.steps;
      progress.update(first_step * plan.chains + pipe.paths_completed());
      report();
    }
    at = "the last passes' records";
    pipe.drain();
    if (s.checkpoint) save(steps_done);
    progress.update(first_step * plan.chains + pipe.paths_completed());
    report();
    progress.finish();
    cs.counters = read_chain_counters(dev, sizes);
    st.resumed = first_step * plan.chains;
  }
  // with b = 0 the chains would have found nothing: the steps count as run, on a black image
  cs.steps = b > 0 || st.stopped ? steps_done : plan.steps;
  cs.steps_per_pass = plan.steps_per_pass;
  cs.mutations = cs.steps * plan.chains;
  at = "finishing the render";
  // The film's count is the mutations, steps that ran or not: with b = 0 the image is black.
  if (!(b > 0)) pipe.count_paths(Estimator::Camera, cs.mutations);
  pipe.finish();
  st.pipeline = pipe.stats();
  st.device = dev.stats();
  if (s.film == FilmMode::Device) st.pipeline.film.rejected_coords = st.device.device_film_rejected;
  cs.state_bytes = st.device.sampling_bytes;
  st.samples = cs.mutations;
  st.host_film_bytes = ctx.film.memory_bytes();
  st.seconds = seconds_since(t_loop);
  return st;
}

}  // namespace rf
