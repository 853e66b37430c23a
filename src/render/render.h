// render.h: running an integrator over a sample-index range into a film, on any device.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "device/backend.h"
#include "film/film.h"
#include "render/chain_state.h"
#include "render/index_source.h"
#include "render/integrator.h"
#include "render/record_pipeline.h"
#include "scene/scene.h"

namespace rf {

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

// Where a render stopped, to continue from (render/checkpoint.h keeps it on disk).
struct ResumeState {
  uint64_t done = 0;   // samples done past first_index (Markov chains: mutations, steps x chains)
  uint32_t batch = 0;  // the samples per batch it ran (the same on resume: the same additions)
  // Markov chains: chains > 0
  uint32_t chains = 0, steps_per_pass = 0;
  uint64_t steps = 0;      // steps done by every chain
  RfChainParams params{};  // the normalization and record weights the bootstrap gave
  ChainStats stats;        // the bootstrap's b, its error, its samples and time
  ChainSnapshot chain_state;
};

struct RenderSettings {
  const Integrator* integrator = &integrator_named("pt");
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
  // (RenderStats::samples, ::stopped). An interrupt, a cancel (app/main.cpp, the Python module).
  std::function<bool()> stop;
  // The time budget: asked as `stop` is, but only once this run has done a batch (Markov
  // chains: their bootstrap and a pass of steps), so that a budget shorter than one batch still
  // gives an image of what one batch holds.
  std::function<bool()> out_of_time;
  // Checkpoints: asked at every batch (pass) boundary; when it says yes, the records in flight
  // are added to the film and `checkpoint` is called with where the render stands (the film
  // holds exactly those samples). Also called once at the end, stopped or complete.
  std::function<bool()> checkpoint_due;
  std::function<void(const ResumeState&)> checkpoint;
  // Continue a render from here: the film already holds its sums and path counts; s.samples
  // is the whole render's, s.batch (index integrators) or s.chains (Markov chains) its own.
  const ResumeState* resume = nullptr;
  // Index integrators: where the batches' indices come from, shared with other devices
  // (render/multi_device.h); nullptr: [first_index, + samples) in order, on this device alone.
  IndexSource* source = nullptr;
  // Where set, the samples (Markov chains: mutations) whose records are in the film are added
  // here as they arrive, from the render's threads: the progress of several devices together,
  // and what a caller that polls (the Python package's progress callback) reads.
  std::atomic<uint64_t>* completed = nullptr;
  // Where set, what the progress line counts instead of this process's own samples (rank 0 of
  // an MPI render: the samples handed out to every rank).
  std::function<uint64_t()> progress_count;
};

// One device's part of a render of several (render/multi_device.h), for the summary.
struct DeviceShare {
  std::string name;
  uint64_t samples = 0, batches = 0, records = 0;
  double seconds = 0;  // its render loop
  double device_seconds = 0, copy_seconds = 0, contribute_seconds = 0, wait_seconds = 0;
};

struct RenderStats {
  double seconds = 0;        // the render loop, to the last record in the film
  double setup_seconds = 0;  // scene upload, kernels or ray-query structure, buffers
  uint64_t samples = 0;      // the samples done (fewer than asked when stopped), resumed ones included
  uint64_t resumed = 0;      // of those, the samples a checkpoint held
  uint64_t checkpoints = 0;  // checkpoints written, and the time they took (the film waits)
  double checkpoint_seconds = 0;
  uint32_t batch = 0;
  uint64_t batches = 0;
  uint64_t light_bounces = 0;  // light passes run (over all batches)
  PipelineStats pipeline;      // the host's side: contribution, waits, records
  DeviceStats device;          // the device's side: compute, copies, memory
  size_t host_film_bytes = 0;
  std::string film_storage;  // how the host film was placed and stored (for the summary)
  ChainStats chains;         // pssmlt, mmlt
  bool stopped = false;      // settings.stop ended the render before all its samples
  std::vector<DeviceShare> shares;  // several devices: each one's part (empty for one device)
};

// The kernels' per-batch parameters for these settings (index_base, count, bounce left 0).
RfBatchParams batch_params(const CompiledScene& scene, const RenderSettings& s);

// What every render asks of a device: the batch (records per staging slot), the ring, the film
// and transfer modes, the seed; the integrator adds its state and passes.
PassSetup pass_setup(const RenderSettings& s, uint32_t batch);

// Renders settings.samples samples of settings.integrator into `film` (adds to what it
// holds), or as many whole batches of them as run before settings.stop says to stop.
// Throws std::invalid_argument for settings that cannot work on this device.
RenderStats render(Backend& device, const CompiledScene& scene, const RfCamera& camera, const RenderSettings& s,
                   Film& film);

}  // namespace rf
