// render_job.h: one render as every front end runs it. A RenderJob is planned once from a
// scene and a request (the render's options, a part, checkpoints and resume, the outputs it
// will write, the film), which checks everything that can be checked before any work: the
// options against the scene, parts, MPI, the devices, the identity of a checkpoint to resume
// or a film to continue, outputs that would replace an input, the film's placement. run()
// then renders with callbacks for progress and cancel, writes the checkpoints, and under MPI
// shares the indices and reduces the films to rank 0. The command (app/main.cpp) and the
// Python module (python/module.cpp) only map their arguments and write the outputs.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "film/film.h"
#include "mpi/world.h"
#include "render/checkpoint.h"
#include "render/render.h"
#include "render/render_options.h"
#include "scene/scene.h"

namespace rf {

using Identity = std::vector<std::pair<std::string, std::string>>;

struct JobRequest {
  RenderOptions options;
  std::string part;  // "K/N": the K-th of N disjoint index ranges; "": all
  // Checkpoints (render/checkpoint.h): written to `checkpoint` every `checkpoint_every`
  // seconds, when stopped, and at the end; `resume_args` are kept in it for a resume alone.
  std::string checkpoint;
  double checkpoint_every = 600;
  std::vector<std::string> resume_args;
  std::string resume;  // a checkpoint to continue ("": none)
  // The files the front end will write, with the flags that name them: none may replace an
  // input of the render, nor another output. `image` is the image output ("": none).
  std::string image;
  std::vector<std::pair<std::string, std::string>> outputs;
  // The film. `film` set: render into it (a film a Python caller continues or starts; its
  // size must be the render's). Else `make_film` where set (called with the size and the
  // film's threads), else the job places one: in memory, or out of core in bands under
  // film_dir (default: the image's directory, else $TMPDIR or /var/tmp).
  Film* film = nullptr;
  std::function<Film*(int width, int height, int threads)> make_film;
  uint64_t film_memory = 0;  // 0: what the system has available, less a margin
  std::string film_dir;
  bool huge_pages = true;
  int film_threads = 0;  // 0: one on a CPU device, else every core but one
  // `film` holds samples: the render continues it with the next samples of the same render,
  // whose identity the film holds, from index continue_at (-1: it holds no single render's).
  bool continues = false;
  Identity continue_identity;
  int64_t continue_at = -1;
  // Under MPI: the world of ranks (nullptr: this process alone) and how they share indices.
  World* world = nullptr;
  Schedule mpi_schedule = Schedule::Dynamic;
};

// What run() is told and tells back.
struct JobCallbacks {
  std::function<bool()> stop;               // asked at every batch boundary: true stops there
  std::atomic<uint64_t>* completed = nullptr;  // samples whose records are in the film, as they come
  bool quiet = false;                       // no progress line
  std::function<void(const std::string&)> warn;  // a checkpoint that could not be written
  // Asked once the devices are open, before the first sample (the command says what it
  // renders on, and under MPI every rank agrees to start): false renders nothing.
  std::function<bool()> start;
};

class RenderJob {
 public:
  // Plans the render: throws std::invalid_argument (a one-line message naming the option) for
  // anything that cannot work, before any device is opened or any sample rendered.
  static std::unique_ptr<RenderJob> plan(Scene& scene, const JobRequest& request);
  RenderJob(const RenderJob&) = delete;
  RenderJob& operator=(const RenderJob&) = delete;

  // Opens the devices and renders. Under MPI every rank calls it; only rank 0's film holds
  // the image afterwards (ranks() has every rank's share). A failing device's DeviceError
  // says where the last checkpoint stands.
  RenderStats run(const JobCallbacks& callbacks);

  const RenderSettings& settings() const { return m_s; }
  int width() const { return m_width; }
  int height() const { return m_height; }
  uint64_t total_samples() const { return m_total; }  // of the whole render (a part's too)
  uint64_t part_k() const { return m_part_k; }
  uint64_t part_n() const { return m_part_n; }  // 0: not a part
  const RfCamera& camera() const { return m_camera; }
  const DeviceSet& devices() const { return m_devices; }
  const CompiledScene& compiled() const { return *m_devices.scene; }
  Film& film() const { return *m_film; }
  const std::string& placement() const { return m_placement; }  // how the job placed the film
  // What the image depends on (render_options.h, render_identity).
  const Identity& identity() const;
  const Checkpoint* resumed() const { return m_resuming ? &m_saved : nullptr; }
  bool checkpoints() const { return !m_req.checkpoint.empty(); }
  const std::string& checkpoint_error() const { return m_checkpoint_error; }  // "" when the last one was written
  const ReduceStats& reduced() const { return m_reduced; }
  const std::vector<RankShare>& ranks() const { return m_ranks; }
  std::string device_names() const { return m_devices.names(); }
  bool started() const { return m_started; }  // run() got past JobCallbacks::start

 private:
  RenderJob() = default;
  Scene* m_scene = nullptr;
  JobRequest m_req;
  RenderSettings m_s;
  int m_width = 0, m_height = 0;
  double m_budget = 0;
  uint64_t m_total = 0, m_part_k = 0, m_part_n = 0;
  RfCamera m_camera{};
  DeviceSet m_devices;
  mutable Identity m_identity;
  mutable bool m_identity_done = false;
  Identity m_checkpoint_identity;
  bool m_resuming = false;
  Checkpoint m_saved;
  std::unique_ptr<Film> m_own_film;
  Film* m_film = nullptr;
  std::string m_placement;
  std::string m_checkpoint_error;
  bool m_checkpoint_replaces_resume = false;
  int64_t m_checkpointed = -1;  // samples the checkpoint file holds now (-1: none written)
  bool m_started = false;
  ReduceStats m_reduced;
  std::vector<RankShare> m_ranks;
};

}  // namespace rf
