// record_pipeline.h: the record stream from the device to the film (DESIGN M4-M6).
//
// A ring of staging buffers. The integrator acquires a slot, enqueues kernels that write
// records into it, and submits it with the event of its last kernel. Then, by film mode:
//   host + copy:  the transfer queue copies the slot to pinned host memory once the kernel is
//                 done, while the compute queue runs the next work (a discrete GPU);
//   host + map:   the slot lives in host-visible memory and is mapped in place, no copy
//                 (PoCL, integrated GPUs: docs/pipeline.md says why);
//   device:       a kernel adds the records into a device-side image (the atomic baseline);
//   discard:      nothing (bounds what the film can cost).
// A slot is contributed (scatter-added into the film) when the ring needs it again or at
// drain(), so the host adds chunk k while the device computes chunk k+1.
#pragma once
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "device/device.h"
#include "film/film.h"

namespace rf {

enum class FilmMode { Host, Device, Discard };

// A kernel's completion event with the stage it belongs to, for per-stage device time.
struct StageEvent {
  Event event;
  const char* stage;
};
using StageEvents = std::vector<StageEvent>;
enum class TransferMode { Auto, Copy, Map };

const char* film_mode_name(FilmMode m);
const char* transfer_mode_name(TransferMode m);

struct PipelineStats {
  double device_seconds = 0;                                  // profiled kernel time
  std::vector<std::pair<std::string, double>> stage_seconds;  // the same, by stage, in first-seen order
  double copy_seconds = 0;                                    // profiled record copy (or map) time
  double contribute_seconds = 0;                              // host scatter-add
  double wait_seconds = 0;                                    // host blocked on the device
  uint64_t chunks = 0;
  uint64_t records = 0;  // record slots moved (including empty ones)
  ContributeStats film;
};

class RecordPipeline {
 public:
  struct Slot {
    Mem dev;                 // what kernels write
    Mem pinned;              // copy mode: host-side destination
    float4* host = nullptr;  // copy mode: mapped pointer of `pinned`
    bool busy = false;
  };

  RecordPipeline(DeviceContext& ctx, int num_slots, size_t capacity_records, FilmMode film, TransferMode transfer,
                 Film* host_film, cl_mem device_image, cl_program film_program);
  ~RecordPipeline();

  size_t capacity() const { return m_capacity; }
  TransferMode transfer() const { return m_transfer; }
  size_t staging_bytes() const { return m_staging_bytes; }

  // A free slot; contributes the oldest submitted chunk first if the ring is full.
  Slot& acquire();
  // `count` records of `slot` become valid when `done` (the last kernel writing them)
  // completes; `kernels` are that chunk's kernel events, summed into device time. The paths
  // they represent are added to the film's count when the chunk is contributed.
  void submit(Slot& slot, uint32_t count, StageEvents kernels, Estimator est, uint64_t paths);
  // Contributes every pending chunk.
  void drain();
  const PipelineStats& stats() const { return m_stats; }
  // Total paths submitted per estimator (for device and discard modes, where no host film counts them).
  uint64_t paths_submitted(Estimator e) const { return m_paths[static_cast<int>(e)]; }
  // Paths whose records have all reached the film (what progress reports).
  uint64_t paths_completed() const { return m_paths_done; }

 private:
  struct Pending {
    Slot* slot;
    uint32_t count;
    StageEvents kernels;
    Event ready;  // copy or map finished
    float4* mapped = nullptr;
    Estimator est;
    uint64_t paths;
  };
  void complete_oldest();

  DeviceContext& m_ctx;
  std::vector<Slot> m_slots;
  size_t m_capacity;
  size_t m_staging_bytes = 0;
  FilmMode m_film_mode;
  TransferMode m_transfer;
  Film* m_film;
  cl_mem m_device_image;
  Kernel m_add_kernel;
  Mem m_rejected;  // device mode: count of rejected records
  std::deque<Pending> m_pending;
  size_t m_next = 0;
  PipelineStats m_stats;
  uint64_t m_paths[2] = {0, 0};
  uint64_t m_paths_done = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0);

}  // namespace rf
