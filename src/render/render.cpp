#include "render/render.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "render/integrator.h"
#include "shared/rf_lt.h"
#include "shared/rf_types.h"
#include "util/progress.h"

namespace rf {
namespace {

// One batch's passes on a backend, their records through the pipeline.
class Passes final : public BatchPasses {
 public:
  Passes(Backend& dev, RecordPipeline& pipe, RfBatchParams& bp, bool morton, int max_depth, RenderStats& st,
         double& flag_wait)
      : m_dev(dev), m_pipe(pipe), m_bp(bp), m_morton(morton), m_max_depth(max_depth), m_st(st), m_flag_wait(flag_wait) {}

  void sample_pass(int pass, Estimator est) override {
    Launch l = launch(pass);
    l.ordered = m_morton;
    l.slot = m_pipe.acquire();
    m_dev.launch(l);
    m_pipe.submit(l.slot, l.records, est, m_bp.count);
  }

  // One pass per bounce, each bounce's records in their own slot, so the records of bounce k
  // are moved while bounce k+1 computes. A batch's bounces end at max_depth, or once a bounce
  // leaves no sample alive: that is asked kFlagLag bounces behind, so that the device never
  // waits for the host's question, and at most kFlagLag bounces run idle (an unlimited depth
  // costs only the bounces the paths use).
  void bounce_passes(int start, int bounce, Estimator est) override {
    constexpr int kFlagLag = 2;
    for (int b = 0; b < m_max_depth; ++b) {
      if (b >= kFlagLag) {
        auto tw = std::chrono::steady_clock::now();
        const bool alive = m_dev.alive(b - kFlagLag);
        m_flag_wait += seconds_since(tw);
        if (!alive) break;
      }
      m_bp.bounce = b;
      Launch l = launch(b == 0 ? start : bounce);
      l.alive = true;
      l.slot = m_pipe.acquire();
      m_dev.launch(l);
      m_pipe.submit(l.slot, l.records, est, b == 0 ? m_bp.count : 0);
      m_st.light_bounces += 1;
    }
  }

 private:
  Launch launch(int pass) const {
    Launch l;
    l.pass = pass;
    l.items = l.records = m_bp.count;
    l.bp = m_bp;
    return l;
  }
  Backend& m_dev;
  RecordPipeline& m_pipe;
  RfBatchParams& m_bp;
  bool m_morton;
  int m_max_depth;
  RenderStats& m_st;
  double& m_flag_wait;
};

}  // namespace

RfBatchParams batch_params(const CompiledScene& scene, const RenderSettings& s) {
  RfBatchParams bp{};
  bp.seed = s.seed;
  bp.max_depth = s.max_depth;
  bp.rr_depth = s.rr_depth;
  bp.random_image = s.random_image ? 1 : 0;
  bp.sorted = s.morton ? 1 : 0;
  bp.num_lights = static_cast<int>(scene.lights.size());
  bp.scene_epsilon = scene.epsilon;
  bp.env_light = scene.env_light;
  bp.mis = s.integrator->mis() ? 1 : 0;
  bp.hide_emitters = s.hide_emitters ? 1 : 0;
  return bp;
}

PassSetup pass_setup(const RenderSettings& s, uint32_t batch) {
  PassSetup setup;
  setup.batch = batch;
  setup.slots = s.staging_buffers;
  setup.film = s.film;
  setup.transfer = s.transfer;
  setup.seed = s.seed;
  setup.random_image = s.random_image;
  // camera paths sample with the render's seed, light paths with it salted (rf_lt.h)
  setup.sampler_seeds = {s.seed, lt_sampler_seed(s.seed)};
  return setup;
}

RenderStats render(Backend& dev, const CompiledScene& scene, const RfCamera& camera, const RenderSettings& s,
                   Film& film) {
  if (!s.integrator) throw std::invalid_argument("render: no integrator");
  const Integrator& integ = *s.integrator;
  if (s.staging_buffers < 1 || s.staging_buffers > 8)
    throw std::invalid_argument("--staging-buffers must be between 1 and 8");
  if (s.max_depth < 1) throw std::invalid_argument("--max-depth must be at least 1");
  if (film.width() != camera.width || film.height() != camera.height)
    throw std::invalid_argument("film and camera sizes differ");
  if ((s.checkpoint || s.resume) && s.film != FilmMode::Host)
    throw std::invalid_argument("checkpoints keep the host film: --film host");
  if (s.resume && (s.resume->chains > 0) != integ.chains())
    throw std::invalid_argument(std::string("the render to resume is not one of ") + integ.name());
  // A device that fails says which device and what the render was doing.
  std::string step = "setup (the scene's upload, kernels, buffers)";
  RenderContext ctx{dev, scene, camera, s, film, step};
  try {
    return integ.render(ctx);
  } catch (const DeviceError& e) {
    throw DeviceError(dev.desc().name + " failed in " + step + ": " + e.what());
  }
}

// The batch driver: batches of sample indices, each the integrator's passes.
RenderStats BatchIntegrator::render(RenderContext& ctx) const {
  Backend& dev = ctx.dev;
  const RenderSettings& s = ctx.s;
  Film& film = ctx.film;
  std::string& step = ctx.step;
  if (s.resume && s.resume->done > s.samples)
    throw std::invalid_argument("the render to resume has done " + std::to_string(s.resume->done) +
                                " samples, more than the " + std::to_string(s.samples) + " asked for");
  RenderStats st;
  auto t0 = std::chrono::steady_clock::now();
  uint32_t batch = s.batch ? s.batch : dev.default_batch(s.staging_buffers);
  if (static_cast<uint64_t>(batch) * sizeof(float4) * s.staging_buffers > kMaxStagingBytes)
    throw std::invalid_argument("--batch " + std::to_string(batch) + " with " + std::to_string(s.staging_buffers) +
                                " staging buffers exceeds the 16 MiB staging limit");
  if (s.samples > 0 && batch > s.samples) batch = static_cast<uint32_t>(s.samples);
  st.batch = batch;

  PassSetup setup = pass_setup(s, batch);
  declare(setup);
  setup.ordered = setup.ordered && s.morton;
  dev.begin(ctx.scene, ctx.camera, setup);
  RecordPipeline pipe(dev, s.staging_buffers, s.film, &film);

  RfBatchParams bp = batch_params(ctx.scene, s);

  // progress counts samples: an IBPT sample is a camera and a light path
  const uint64_t per_sample = paths_per_sample(Estimator::Camera) + paths_per_sample(Estimator::Light);
  const uint64_t resumed = s.resume ? s.resume->done : 0;
  Progress progress(s.samples, unit(), s.quiet);
  progress.start_from(resumed);
  auto t_loop = std::chrono::steady_clock::now();
  double flag_wait = 0;  // the host waiting to learn whether light paths are alive
  Passes passes(dev, pipe, bp, setup.ordered, s.max_depth, st, flag_wait);
  uint64_t done = resumed;
  RangeQueue own(s.first_index + resumed, s.first_index + s.samples);
  IndexSource& source = s.source ? *s.source : own;
  uint64_t reported = 0;  // samples added to *s.completed
  auto report = [&] {
    const uint64_t now = pipe.paths_completed() / per_sample;
    progress.update(resumed + now);
    if (s.completed) s.completed->fetch_add(now - reported);
    reported = now;
  };
  // A checkpoint: every record of the batches done in the film, then the film and the index.
  auto save = [&] {
    auto tc = std::chrono::steady_clock::now();
    step = "a checkpoint after " + std::to_string(done) + " samples";
    pipe.drain();
    ResumeState r;
    r.done = done;
    r.batch = batch;
    s.checkpoint(r);
    st.checkpoints += 1;
    st.checkpoint_seconds += seconds_since(tc);
  };
  while (done < s.samples) {
    if ((s.stop && s.stop()) || (s.out_of_time && done > resumed && s.out_of_time())) {
      st.stopped = true;
      break;
    }
    if (s.checkpoint && s.checkpoint_due && done > resumed && s.checkpoint_due()) save();
    IndexRange r;
    if (!source.next(batch, &r)) break;
    const uint32_t n = static_cast<uint32_t>(r.size());
    step = "batch " + std::to_string(st.batches + 1) + " (samples " + std::to_string(r.begin) + " to " +
           std::to_string(r.end - 1) + ")";
    bp.index_base = r.begin;
    bp.count = n;
    run_batch(passes);
    done += n;
    st.batches += 1;
    report();
  }
  step = "the last batches' records";
  pipe.drain();
  if (s.checkpoint) save();
  step = "finishing the render";
  pipe.finish();
  report();
  progress.finish();
  st.pipeline = pipe.stats();
  st.pipeline.wait_seconds += flag_wait;
  st.device = dev.stats();
  if (s.film == FilmMode::Device) st.pipeline.film.rejected_coords = st.device.device_film_rejected;
  st.samples = done;
  st.resumed = resumed;
  st.host_film_bytes = film.memory_bytes();
  st.seconds = seconds_since(t_loop);
  st.setup_seconds = seconds_since(t0) - st.seconds;
  return st;
}

}  // namespace rf
