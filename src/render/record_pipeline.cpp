#include "render/record_pipeline.h"

namespace rf {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RecordPipeline::RecordPipeline(Backend& device, int num_slots, FilmMode film, Film* host_film)
    : m_dev(device), m_busy(static_cast<size_t>(num_slots), false), m_film_mode(film), m_film(host_film) {}

int RecordPipeline::acquire() {
  const int s = static_cast<int>(m_next);
  // Chunks complete in submission order, so the oldest pending chunk owns this slot.
  while (m_busy[m_next]) complete_oldest();
  m_next = (m_next + 1) % m_busy.size();
  return s;
}

void RecordPipeline::submit(int slot, uint32_t count, Estimator est, uint64_t paths) {
  RF_CHECK(slot >= 0 && static_cast<size_t>(slot) < m_busy.size() && !m_busy[static_cast<size_t>(slot)]);
  m_paths[static_cast<int>(est)] += paths;
  m_busy[static_cast<size_t>(slot)] = true;
  m_pending.push_back({slot, count, est, paths});
}

void RecordPipeline::complete_oldest() {
  Pending p = m_pending.front();
  m_pending.pop_front();
  auto t0 = std::chrono::steady_clock::now();
  const float4* recs = m_dev.wait_records(p.slot, p.count);
  m_stats.wait_seconds += seconds_since(t0);
  if (m_film_mode == FilmMode::Host && recs && p.count > 0) {
    auto t1 = std::chrono::steady_clock::now();
    m_stats.film.merge(m_film->contribute(recs, p.count));
    m_stats.contribute_seconds += seconds_since(t1);
  }
  m_dev.release(p.slot);
  if (m_film_mode == FilmMode::Host) m_film->add_paths(p.est, p.paths);
  m_stats.records += p.count;
  m_paths_done += p.paths;
  m_stats.chunks += 1;
  m_busy[static_cast<size_t>(p.slot)] = false;
}

void RecordPipeline::drain() {
  while (!m_pending.empty()) complete_oldest();
}

void RecordPipeline::count_paths(Estimator est, uint64_t paths) {
  m_paths[static_cast<int>(est)] += paths;
  if (m_film_mode == FilmMode::Host) m_film->add_paths(est, paths);
}

void RecordPipeline::finish() {
  drain();
  const std::vector<float> image = m_dev.end();
  if (!image.empty()) m_film->add_image(image.data());
  if (m_film_mode != FilmMode::Host)
    for (Estimator e : {Estimator::Camera, Estimator::Light}) m_film->add_paths(e, m_paths[static_cast<int>(e)]);
}

}  // namespace rf
