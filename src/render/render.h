// render.h: running an integrator over a sample-index range into a film, on any device.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "device/backend.h"
#include "film/film.h"
#include "render/record_pipeline.h"
#include "scene/scene.h"

namespace rf {

struct RenderSettings {
  std::string integrator = "pt";
  uint64_t samples = 0;      // camera samples (paths) over the whole image
  uint64_t first_index = 0;  // global index of the first sample (resume / split by range)
  int max_depth = 6;
  int rr_depth = 1 << 30;  // Russian roulette from this depth; default off
                           // (max_depth may be kUnlimitedDepth: paths end by roulette or escape)
  uint32_t seed = 0;
  FilmMode film = FilmMode::Host;
  TransferMode transfer = TransferMode::Auto;
  bool morton = true;
  bool random_image = false;
  int staging_buffers = 3;
  uint32_t batch = 0;          // 0: chosen for the device
  bool quiet = false;          // no progress output
  bool hide_emitters = false;  // the camera sees through area emitters and not the environment
  // Markov chains (pssmlt, mmlt; render/markov.h): samples counts mutations.
  float large_step = 0.3f;  // probability of a large step
  uint64_t bootstrap = 0;   // bootstrap samples; 0: chosen from the mutations and chains
  uint32_t chains = 0;      // 0: as many as the staging ring holds, at most kDefaultChains
  // Asked before every batch (Markov chains: every pass); true stops the render there: the
  // batches started finish, and the film holds exactly the samples of the batches done
  // (RenderStats::samples, ::stopped). An interrupt or a time budget (app/main.cpp).
  std::function<bool()> stop;
};

// What the Markov chains did (the summary's lines for pssmlt and mmlt).
struct ChainStats {
  uint32_t chains = 0;
  uint64_t steps = 0;  // per chain
  uint32_t steps_per_pass = 0;
  uint64_t mutations = 0;     // chains x steps
  uint64_t bootstrap = 0;     // bootstrap samples (MMLT: each at every path length)
  bool every_length = false;  // MMLT: the bootstrap evaluated each sample at every path length
  double b = 0;               // the normalization: bootstrap mean of the contribution I
  double b_stderr = 0;        // its standard error over the bootstrap samples
  double bootstrap_seconds = 0;
  size_t state_bytes = 0;  // device memory of the chains' state
  ChainCounters counters;
};

struct RenderStats {
  double seconds = 0;        // the render loop, to the last record in the film
  double setup_seconds = 0;  // scene upload, kernels or ray-query structure, buffers
  uint64_t samples = 0;      // the samples done (fewer than asked when stopped)
  uint32_t batch = 0;
  uint64_t batches = 0;
  uint64_t light_bounces = 0;  // light passes run (over all batches)
  PipelineStats pipeline;      // the host's side: contribution, waits, records
  DeviceStats device;          // the device's side: compute, copies, memory
  size_t host_film_bytes = 0;
  std::string film_storage;  // how the host film was placed and stored (for the summary)
  ChainStats chains;         // pssmlt, mmlt
  bool stopped = false;      // settings.stop ended the render before all its samples
};

class Integrator;
// The kernels' per-batch parameters for these settings (index_base, count, bounce left 0).
RfBatchParams batch_params(const CompiledScene& scene, const RenderSettings& s, const Integrator& integ);

// What every render asks of a device: the batch (records per staging slot), the ring, the film
// and transfer modes, the seed; the caller adds what its integrator traces.
PassSetup pass_setup(const RenderSettings& s, uint32_t batch);

// Renders settings.samples paths into `film` (adds to what it holds), or as many whole batches
// of them as run before settings.stop says to stop.
// Throws std::invalid_argument for settings that cannot work on this device.
RenderStats render(Backend& device, const CompiledScene& scene, const RfCamera& camera, const RenderSettings& s,
                   Film& film);

}  // namespace rf
