// record_pipeline.h: the record stream from a device to the film (docs/design.md M4-M6), for any
// backend (src/device/backend.h).
//
// A ring of staging slots. The integrator acquires a slot, starts a pass that writes records
// into it, and submits it. A slot is contributed (scatter-added into the host film) when the
// ring needs it again or at drain(), so the host adds chunk k while the device computes chunk
// k+1. How the records reach the host (a copy, a map, host memory already) is the backend's.
#pragma once
#include <chrono>
#include <cstdint>
#include <deque>

#include "device/backend.h"
#include "film/film.h"

namespace rf {

struct PipelineStats {
  double contribute_seconds = 0;  // host scatter-add
  double wait_seconds = 0;        // host blocked on the device
  uint64_t chunks = 0;
  uint64_t records = 0;  // record slots moved (including empty ones)
  ContributeStats film;
};

class RecordPipeline {
 public:
  RecordPipeline(Backend& device, int num_slots, FilmMode film, Film* host_film);

  // A free slot; contributes the oldest submitted chunk first if the ring is full.
  int acquire();
  // `count` records are being written into `slot` by the pass just started; the paths they
  // represent are added to the film's count when the chunk is contributed.
  void submit(int slot, uint32_t count, Estimator est, uint64_t paths);
  // Contributes every pending chunk.
  void drain();
  // Paths that wrote no records (a chain render whose bootstrap found no light: its steps
  // count, on a black image); they are counted as submitted ones are.
  void count_paths(Estimator est, uint64_t paths);
  // The render is over: drains, ends the device, adds the device film's image where it kept
  // one, and counts the paths where no host film counted them as they arrived (device,
  // discard). The pipeline alone counts a render's paths into the film.
  void finish();
  const PipelineStats& stats() const { return m_stats; }
  // Paths whose records have all reached the film (what progress reports).
  uint64_t paths_completed() const { return m_paths_done; }

 private:
  struct Pending {
    int slot;
    uint32_t count;
    Estimator est;
    uint64_t paths;
  };
  void complete_oldest();

  Backend& m_dev;
  std::vector<bool> m_busy;
  FilmMode m_film_mode;
  Film* m_film;
  std::deque<Pending> m_pending;
  size_t m_next = 0;
  PipelineStats m_stats;
  uint64_t m_paths[2] = {0, 0};  // submitted (and counted without records), per estimator
  uint64_t m_paths_done = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0);

}  // namespace rf
