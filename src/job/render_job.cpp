#include "job/render_job.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "film/placement.h"
#include "util/cpus.h"
#include "util/index_range.h"
#include "util/paths.h"

namespace rf {

std::unique_ptr<RenderJob> RenderJob::plan(Scene& scene, const JobRequest& req) {
  std::unique_ptr<RenderJob> job(new RenderJob());
  RenderJob& j = *job;
  j.m_scene = &scene;
  j.m_req = req;
  const RenderOptions& o = req.options;
  const ResolvedRender rr = resolve_render(scene, o);
  RenderSettings& s = j.m_s;
  s = rr.settings;
  j.m_width = rr.width;
  j.m_height = rr.height;
  j.m_budget = rr.time_budget;
  j.m_total = s.samples;
  const Integrator& integ = *s.integrator;
  // --part K/N: the K-th of N disjoint ranges of the render's sample indices (docs/distributed.md)
  if (!req.part.empty()) {
    parse_part(req.part, &j.m_part_k, &j.m_part_n);
    if (integ.chains())
      throw std::invalid_argument("--part applies to pt, lt and ibpt: Markov chains are not split by sample index");
    const IndexRange pr = part_range(j.m_total, j.m_part_k, j.m_part_n);
    if (pr.size() == 0)
      throw std::invalid_argument("--part " + req.part + ": " + std::to_string(j.m_total) + " samples make no part " +
                                  std::to_string(j.m_part_k) + " of " + std::to_string(j.m_part_n));
    s.first_index = pr.begin;
    s.samples = pr.size();
  }
  const bool checkpoints = !req.checkpoint.empty();
  j.m_resuming = !req.resume.empty();
  if (req.world && req.world->distributed()) {
    if (integ.chains())
      throw std::invalid_argument(std::string("--integrator ") + integ.name() +
                                  ": Markov chains are not split over MPI ranks");
    if (checkpoints || j.m_resuming)
      throw std::invalid_argument("checkpoints and resume are for renders in one process, not under MPI");
  }
  std::string film_dir = req.film_dir;
  if (!film_dir.empty()) {  // given: it must be there, whether or not the film will need it
    struct stat sb;
    if (stat(film_dir.c_str(), &sb) != 0 || !S_ISDIR(sb.st_mode))
      throw std::invalid_argument(o.name("--film-dir") + " " + film_dir + ": no such directory");
  } else {
    const std::string& out = req.image;
    const size_t slash = out.find_last_of('/');
    const char* tmp = std::getenv("TMPDIR");
    film_dir = !out.empty() ? (slash == std::string::npos ? "." : (slash == 0 ? "/" : out.substr(0, slash)))
                            : (tmp && *tmp ? tmp : "/var/tmp");
  }
  j.m_devices = compile_for_devices(scene, choose_devices(o, rr));
  const std::vector<DeviceDesc>& descs = j.m_devices.descs;
  if (descs.size() > 1 && (checkpoints || j.m_resuming))
    throw std::invalid_argument(o.name("--device") + " " + o.device +
                                ": checkpoints and resume are for renders on one device");
  j.m_camera = make_camera(scene.camera, j.m_width, j.m_height, scene.filter);
  if ((checkpoints || j.m_resuming) && s.film != FilmMode::Host)
    throw std::invalid_argument(std::string(checkpoints ? "--checkpoint" : "--resume") +
                                " keeps the host film, not --film " + o.film);
  if (checkpoints) check_checkpoint_path(req.checkpoint, "--checkpoint");
  {
    // No output may replace a file the render reads, nor another output (util/paths.h). The
    // checkpoint resumed from is an input, but for --checkpoint itself, which replaces it.
    FileRoles roles;
    for (const Scene::Input& in : scene.inputs) roles.input(in.path, in.what);
    FileRoles resumed;
    if (j.m_resuming) resumed.input(req.resume, "--resume");
    const bool checkpoint_replaces_resume = j.m_resuming && checkpoints && resumed.is_input(req.checkpoint);
    if (j.m_resuming && !checkpoint_replaces_resume) roles.input(req.resume, "the checkpoint given to --resume");
    for (const auto& [path, flag] : req.outputs) roles.output(path, flag);
    if (checkpoints) roles.output(req.checkpoint, "--checkpoint");
    j.m_checkpoint_replaces_resume = checkpoint_replaces_resume;
  }
  // A checkpoint also holds where its samples start (a part's checkpoint is not another part's).
  if (checkpoints || j.m_resuming) {
    j.m_checkpoint_identity = j.identity();
    j.m_checkpoint_identity.emplace_back("first_index", std::to_string(s.first_index));
  }
  if (j.m_resuming) {
    j.m_saved = read_checkpoint(req.resume);  // the header: what it is a checkpoint of
    const std::string diff = compare_identity(j.m_saved.identity, j.m_checkpoint_identity);
    if (!diff.empty())
      throw std::invalid_argument("--resume " + req.resume + ": not a checkpoint of this render: " + diff);
    if (j.m_saved.state.chains > 0) {
      if (s.samples != j.m_saved.samples)
        throw std::invalid_argument("--resume " + req.resume +
                                    ": Markov chains go on only to the mutations they were started for, " +
                                    std::to_string(j.m_saved.samples) + " (not " + std::to_string(j.m_total) + ")");
      if (!o.chains) s.chains = j.m_saved.state.chains;
    } else {
      if (j.m_saved.state.done > s.samples)
        throw std::invalid_argument("--resume " + req.resume + ": the checkpoint holds " +
                                    std::to_string(j.m_saved.state.done) + " samples, more than the " +
                                    std::to_string(s.samples) + " asked for");
      if (!o.batch) s.batch = j.m_saved.state.batch;  // the same batches: the same additions
    }
  }
  // A film that holds samples is continued: the next samples of the same render.
  if (req.continues) {
    if (integ.chains())
      throw std::invalid_argument(std::string("film: Markov chains (") + integ.name() +
                                  ") do not continue a film; render into a new Film and add them with Film.add");
    if (req.continue_at < 0)
      throw std::invalid_argument(
          "film: it holds samples of no single render to continue (added films, or a Markov-chain render)");
    const std::string diff = compare_identity(req.continue_identity, j.identity(), "the film", "this render");
    if (!diff.empty()) throw std::invalid_argument("film: it holds another render: " + diff);
    s.first_index = static_cast<uint64_t>(req.continue_at);
  }
  // The film is placed before anything renders: one that fits nowhere stops the render here.
  // It takes the host cores the device does not need: a CPU device needs them all.
  const bool any_cpu = std::any_of(descs.begin(), descs.end(), [](const DeviceDesc& d) { return d.type == "CPU"; });
  const int film_threads = req.film_threads > 0 ? req.film_threads : (any_cpu ? 1 : std::max(1, usable_cpus() - 1));
  if (req.film) {
    if (req.film->width() != j.m_width || req.film->height() != j.m_height)
      throw std::invalid_argument("film is " + std::to_string(req.film->width()) + "x" +
                                  std::to_string(req.film->height()) + ", the render " + std::to_string(j.m_width) +
                                  "x" + std::to_string(j.m_height));
    j.m_film = req.film;
  } else if (req.make_film) {
    j.m_film = req.make_film(j.m_width, j.m_height, film_threads);
  } else if (s.film == FilmMode::Discard) {
    j.m_own_film = std::make_unique<MemoryFilm>(j.m_width, j.m_height);
  } else {
    FilmRequest fr;
    fr.width = j.m_width;
    fr.height = j.m_height;
    fr.memory_limit = req.film_memory;
    fr.disk_dir = film_dir;
    fr.huge_pages = req.huge_pages;
    fr.threads = film_threads;
    fr.need_dense = s.film == FilmMode::Device;
    // A bound on the records (one per camera path, one per light vertex), where there is one.
    const uint64_t per_sample = integ.records_per_sample(s.max_depth);
    if (s.max_depth < kUnlimitedDepth && s.samples <= UINT64_MAX / per_sample) fr.max_records = s.samples * per_sample;
    j.m_own_film = place_film(fr, &j.m_placement);
  }
  if (j.m_own_film) j.m_film = j.m_own_film.get();
  if (j.m_resuming) {
    j.m_saved = read_checkpoint(req.resume, j.m_film);
    s.resume = &j.m_saved.state;
    // a resume that checkpoints to its own file: that file holds the samples resumed
    if (j.m_checkpoint_replaces_resume) j.m_checkpointed = static_cast<int64_t>(j.m_saved.state.done);
  }
  return job;
}

const Identity& RenderJob::identity() const {
  if (!m_identity_done) {
    m_identity = render_identity(*m_scene, m_devices, m_camera, m_s, m_width, m_height);
    m_identity_done = true;
  }
  return m_identity;
}

RenderStats RenderJob::run(const JobCallbacks& cb) {
  RenderSettings s = m_s;
  if (m_resuming) s.resume = &m_saved.state;
  Film& film = *m_film;
  World* world = m_req.world;
  const bool distributed = world && world->distributed();
  const bool root = !world || world->rank() == 0;
  s.quiet = cb.quiet || !root;
  s.completed = cb.completed;
  auto last_checkpoint = std::chrono::steady_clock::now();
  if (checkpoints()) {
    const double every = m_req.checkpoint_every;
    s.checkpoint_due = [&last_checkpoint, every] { return seconds_since(last_checkpoint) >= every; };
    s.checkpoint = [&](const ResumeState& state) {
      Checkpoint ck;
      ck.identity = m_checkpoint_identity;
      ck.args = m_req.resume_args;
      ck.width = m_width;
      ck.height = m_height;
      ck.samples = s.samples;
      ck.paths[0] = film.paths(Estimator::Camera);
      ck.paths[1] = film.paths(Estimator::Light);
      ck.state = state;
      try {
        write_checkpoint(m_req.checkpoint, ck, film);
        m_checkpoint_error.clear();
        m_checkpointed = static_cast<int64_t>(state.done);
      } catch (const std::runtime_error& e) {
        // A checkpoint that cannot be written (a full disk) is a warning: the render goes on,
        // the last checkpoint stays.
        m_checkpoint_error = e.what();
        if (cb.warn) cb.warn(std::string(e.what()) + "; the render goes on, the last checkpoint stays");
      }
      last_checkpoint = std::chrono::steady_clock::now();
    };
  }
  m_devices.open(m_req.options.threads ? *m_req.options.threads : 0);
  if (cb.start && !cb.start()) return RenderStats{};
  m_started = true;
  // The time budget and the caller's stop end the render early.
  const auto t_render = std::chrono::steady_clock::now();
  s.stop = cb.stop;
  const double budget = m_budget;
  if (budget > 0) s.out_of_time = [budget, t_render] { return seconds_since(t_render) >= budget; };
  // MPI: the ranks share the indices (rank 0 hands them out, or each takes its interleave)
  std::unique_ptr<RankSource> rank_source;
  if (distributed) {
    rank_source = world->make_source({s.first_index, s.first_index + s.samples}, m_req.mpi_schedule);
    s.source = rank_source.get();
    if (root && m_req.mpi_schedule == Schedule::Dynamic) s.progress_count = [&] { return rank_source->handed_out(); };
    if (root && m_req.mpi_schedule == Schedule::Static) s.quiet = true;  // rank 0 knows only its own share
  }
  RenderStats st;
  try {
    st = render_devices(m_devices.jobs, m_camera, s, film);
    if (distributed) {
      // every rank's film into rank 0's, band by band; the shares to rank 0's summary
      const auto t_finish = std::chrono::steady_clock::now();
      // a rank that stopped (rank 0 interrupted) hands out no more: every rank ends at its next batch
      if (st.stopped) rank_source->close();
      rank_source->finish();  // rank 0: until every rank has asked for its last piece
      const double finish_wait = seconds_since(t_finish);
      RankShare mine;
      mine.host = world->host();
      mine.devices = static_cast<int>(m_devices.jobs.size());
      mine.samples = st.samples, mine.batches = st.batches, mine.records = st.pipeline.records;
      mine.light_bounces = st.light_bounces;
      mine.seconds = st.seconds, mine.device_seconds = st.device.device_seconds;
      mine.copy_seconds = st.device.copy_seconds, mine.contribute_seconds = st.pipeline.contribute_seconds;
      mine.wait_seconds = st.pipeline.wait_seconds, mine.film = st.pipeline.film;
      const bool stopped = world->any(st.stopped);
      m_reduced = world->reduce_film(film);
      m_reduced.wait_seconds += finish_wait;
      m_ranks = world->gather(mine);
      if (root) {
        RenderStats total = st;
        total.samples = total.batches = total.pipeline.records = total.light_bounces = 0;
        total.pipeline.film = {};
        total.device.device_seconds = total.device.copy_seconds = 0;
        total.pipeline.contribute_seconds = total.pipeline.wait_seconds = 0;
        for (const RankShare& k : m_ranks) {
          total.samples += k.samples, total.batches += k.batches, total.pipeline.records += k.records;
          total.light_bounces += k.light_bounces;
          total.device.device_seconds += k.device_seconds, total.device.copy_seconds += k.copy_seconds;
          total.pipeline.contribute_seconds += k.contribute_seconds, total.pipeline.wait_seconds += k.wait_seconds;
          total.pipeline.film.merge(k.film);
        }
        total.stopped = stopped;
        st = total;
      }
    }
  } catch (const DeviceError& e) {
    // The film holds part of a batch: no image, no checkpoint from it; the last one stays.
    if (!checkpoints()) throw;
    const std::string& ck = m_req.checkpoint;
    throw DeviceError(std::string(e.what()) +
                      (m_checkpointed < 0 ? "; no checkpoint was written before"
                                          : "; the last checkpoint, " + ck + ", holds " +
                                                std::to_string(m_checkpointed) + " samples (rayfilm render --resume " +
                                                ck + " continues from it)"));
  }
  st.film_storage = s.film == FilmMode::Host && !m_placement.empty() ? m_placement + "; " + film.storage() : "";
  return st;
}

}  // namespace rf
