#include "render/multi_device.h"

#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "render/integrator.h"
#include "util/progress.h"
#include "util/threads.h"

namespace rf {
namespace {

// The one film as each device's pipeline sees it: additions under one lock (a film's scatter
// is not for several writers), path counts kept per device and added at the end.
class SharedFilm final : public Film {
 public:
  SharedFilm(Film& film, std::mutex& lock) : Film(film.width(), film.height()), m_film(film), m_lock(lock) {}
  ContributeStats contribute(const float4* records, size_t count) override {
    std::lock_guard<std::mutex> g(m_lock);
    return m_film.contribute(records, count);
  }
  void add_image(const float* rgba) override {
    std::lock_guard<std::mutex> g(m_lock);
    m_film.add_image(rgba);
  }
  void add_rows(int y0, int y1, const float4* sums) override {
    std::lock_guard<std::mutex> g(m_lock);
    m_film.add_rows(y0, y1, sums);
  }
  void read_rows(int y0, int y1, float4* out) const override {
    std::lock_guard<std::mutex> g(m_lock);
    m_film.read_rows(y0, y1, out);
  }
  size_t memory_bytes() const override { return m_film.memory_bytes(); }
  std::string storage() const override { return m_film.storage(); }

 private:
  Film& m_film;
  std::mutex& m_lock;
};

void add_stats(RenderStats& t, const RenderStats& d) {
  t.samples += d.samples;
  t.batches += d.batches;
  t.light_bounces += d.light_bounces;
  t.batch = std::max(t.batch, d.batch);
  t.setup_seconds = std::max(t.setup_seconds, d.setup_seconds);
  t.stopped = t.stopped || d.stopped;
  PipelineStats& p = t.pipeline;
  p.contribute_seconds += d.pipeline.contribute_seconds;
  p.wait_seconds += d.pipeline.wait_seconds;
  p.chunks += d.pipeline.chunks;
  p.records += d.pipeline.records;
  p.film.merge(d.pipeline.film);
  DeviceStats& v = t.device;
  v.device_seconds += d.device.device_seconds;
  for (const auto& [stage, sec] : d.device.stage_seconds) v.add_stage(stage, sec);
  v.copy_seconds += d.device.copy_seconds;
  v.build_seconds = std::max(v.build_seconds, d.device.build_seconds);
  v.from_cache = v.from_cache || d.device.from_cache;
  v.transfer = d.device.transfer;
  v.staging_bytes += d.device.staging_bytes;
  v.sampling_bytes += d.device.sampling_bytes;
  v.scene_bytes += d.device.scene_bytes;
  v.device_film_bytes += d.device.device_film_bytes;
  v.device_film_rejected += d.device.device_film_rejected;
}

}  // namespace

RenderStats render_devices(const std::vector<DeviceJob>& jobs, const RfCamera& camera, const RenderSettings& s,
                           Film& film) {
  const Integrator* integ = s.integrator;
  if (!integ) throw std::invalid_argument("render_devices: no integrator");
  if (jobs.empty()) throw std::invalid_argument("render_devices: no device");
  if ((jobs.size() > 1 || s.source) && integ->chains())
    throw std::invalid_argument(std::string("--integrator ") + integ->name() +
                                ": Markov chains run on one device (give one --device)");
  if ((jobs.size() > 1 || s.source) && (s.checkpoint || s.resume))
    throw std::invalid_argument("checkpoints and resume are for renders on one device (give one --device)");
  if (jobs.size() == 1 && !s.progress_count) return render(*jobs[0].device, *jobs[0].scene, camera, s, film);

  RangeQueue own(s.first_index, s.first_index + s.samples);
  IndexSource& queue = s.source ? *s.source : own;
  std::atomic<uint64_t> completed{0};
  std::mutex film_lock;
  std::vector<std::unique_ptr<SharedFilm>> views;
  std::vector<RenderStats> stats(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  RenderSettings ds = s;
  ds.quiet = true;  // one progress line for all, below
  ds.source = &queue;
  ds.completed = &completed;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (size_t i = 0; i < jobs.size(); ++i) {
    views.push_back(std::make_unique<SharedFilm>(film, film_lock));
    try {
      threads.emplace_back([&, i] {
        try {
          stats[i] = render(*jobs[i].device, *jobs[i].scene, camera, ds, *views[i]);
        } catch (...) {
          errors[i] = std::current_exception();
          queue.close();  // the others stop at their next batch
        }
      });
    } catch (const std::system_error& e) {
      queue.close();  // the devices started stop at their next batch, then the error leaves
      for (std::thread& t : threads) t.join();
      throw std::runtime_error(
          thread_refused("the devices' renders", static_cast<int>(i), static_cast<int>(jobs.size()), e));
    }
  }
  Progress progress(s.samples, integ->unit(), s.quiet);
  uint64_t forwarded = 0;  // of `completed`, added to *s.completed (by the watcher, then here)
  auto forward = [&] {
    if (!s.completed) return;
    const uint64_t now = completed.load();
    s.completed->fetch_add(now - forwarded);
    forwarded = now;
  };
  std::atomic<bool> running{true};
  // The progress line's thread: where the system refuses it, the renders go on without it.
  std::thread watcher;
  try {
    watcher = std::thread([&] {
      while (running.load()) {
        progress.update(s.progress_count ? s.progress_count() : completed.load());
        forward();
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
  } catch (const std::system_error&) {
  }
  for (std::thread& t : threads) t.join();
  running.store(false);
  if (watcher.joinable()) watcher.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  progress.update(s.progress_count ? s.progress_count() : completed.load());
  progress.finish();
  forward();

  RenderStats total;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const RenderStats& d = stats[i];
    add_stats(total, d);
    DeviceShare sh;
    sh.name = jobs[i].device->desc().name;
    sh.samples = d.samples;
    sh.batches = d.batches;
    sh.records = d.pipeline.records;
    sh.seconds = d.seconds;
    sh.device_seconds = d.device.device_seconds;
    sh.copy_seconds = d.device.copy_seconds;
    sh.contribute_seconds = d.pipeline.contribute_seconds;
    sh.wait_seconds = d.pipeline.wait_seconds;
    total.shares.push_back(sh);
    film.add_paths(Estimator::Camera, views[i]->paths(Estimator::Camera));
    film.add_paths(Estimator::Light, views[i]->paths(Estimator::Light));
  }
  // A stop asked of all (an interrupt, the time budget) leaves indices no device took (a source
  // shared with other processes: they took the rest).
  total.stopped = total.stopped || (!s.source && total.samples < s.samples);
  total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - total.setup_seconds;
  if (total.seconds < 0) total.seconds = 0;
  total.host_film_bytes = film.memory_bytes();
  return total;
}

}  // namespace rf
