#include "device/native_backend.h"

#include <embree3/rtcore.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "device/embree_scene.h"
#include "film/film.h"
#include "shared/rf_lt.h"
#include "shared/rf_mlt.h"
#include "shared/rf_morton.h"
#include "shared/rf_pt.h"
#include "util/cpus.h"
#include "util/parallel_radix.h"
#include "util/work_queue.h"

namespace rf {
namespace {

// Items per chunk a thread takes: small enough to balance the threads' load at the end of a
// pass, large enough that taking one costs nothing against tracing it.
constexpr uint32_t kGrain = 256;
// Paths per wavefront (trace_camera_paths, light_path_stage): a wave's state, about 70 KB for
// camera paths, stays in a core's L2 cache; 128 and 512 measured the same (docs/devices.md).
constexpr uint32_t kWave = 256;

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      size_t c = line.find(':');
      if (c != std::string::npos) return line.substr(c + 2);
    }
  return "host CPU";
}

std::string instruction_set() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX2__)
  return "AVX2";
#elif defined(__AVX__)
  return "AVX";
#elif defined(__SSE4_2__)
  return "SSE4.2";
#else
  return "baseline x86-64";
#endif
}

int hardware_threads() { return usable_cpus(); }

// `flatten` inlines the calls in a function's body into it (clang 14: one level deep), which
// the stage wrappers below need. GCC inlines recursively: this file then took 55 s and 920 MB
// to compile instead of 8 s, for a 4x larger object, so GCC builds go without it. (clang 19
// counted 1.5 % fewer cycles with it than without, both above clang 14's: docs/devices.md.)
#if defined(__clang__)
#define RF_FLATTEN __attribute__((flatten))
#else
#define RF_FLATTEN
#endif

// The vertex stages with the integrator's constant arguments folded in: pt's and ibpt's
// camera vertex (with_lt 0 or 1), lt's and ibpt's light vertex (mis). `flatten` inlines the
// shared stage into each, so the compiler drops the other integrator's branches; with the
// stages' hot helpers RF_FN_HOT, cachegrind counted 9 % fewer cycles per pt sample and 7 %
// per lt path on cornell.xml (docs/devices.md, "Counted, not timed").
template <int WithLt>
RF_FLATTEN void camera_vertex(const RfSceneView* sc, const RfCamera* cam, RfHit h, RfPtPath* p, RfSampler* smp,
                              int max_depth, int rr_depth, int hide_emitters) {
  pt_path_vertex(sc, cam, h, p, smp, max_depth, rr_depth, WithLt, hide_emitters, 0);
}
template <int Mis>
RF_FLATTEN void light_vertex(const RfSceneView* sc, const RfCamera* cam, RfSampler* smp, int max_depth, int rr_depth,
                             int hide_emitters, bool start, RfLightPath* st, RfHit h, RfLtConnection* c) {
  if (start)  // h is not read: the start has no ray traced yet
    lt_start_vertex(sc, cam, smp, Mis, max_depth, hide_emitters, 0, st, c);
  else
    lt_vertex(sc, cam, smp, Mis, max_depth, rr_depth, hide_emitters, 0, st, h, c);
}

class NativeBackend final : public Backend {
 public:
  NativeBackend(const DeviceDesc& desc, int threads) : m_desc(desc), m_queue(threads, "the native device's workers") {
    for (int t = 0; t < m_queue.threads(); ++t) m_waves.push_back(std::make_unique<Waves>());
  }
  ~NativeBackend() override {
    try {
      m_queue.wait_all();
    } catch (...) {
    }
  }

  const DeviceDesc& desc() const override { return m_desc; }

  uint32_t default_batch(int slots) const override {
    // 32768 samples per thread, as for a CPU OpenCL device, within the staging limit
    const uint64_t max_by_staging = kMaxStagingBytes / (sizeof(float4) * static_cast<uint64_t>(std::max(1, slots)));
    uint64_t want = static_cast<uint64_t>(m_queue.threads()) * 32768;
    return pow2_floor(std::clamp<uint64_t>(want, 16384, max_by_staging));
  }

  void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) override {
    m_queue.wait_all();  // an earlier render on this device is over; start from nothing
    // The device film lives in host memory beside the host film the render ends in: both must fit.
    const uint64_t image_bytes = static_cast<uint64_t>(camera.width) * camera.height * 4 * sizeof(float);
    if (setup.film == FilmMode::Device && 2 * image_bytes > m_desc.global_mem)
      throw std::invalid_argument("--film device: a " + std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height) + " image needs " + std::to_string(image_bytes >> 20) +
                                  " MiB for the device film beside the host film, more than this machine's memory (" +
                                  std::to_string(m_desc.global_mem >> 20) + " MiB) holds twice; use --film host");
    m_stats = DeviceStats{};
    m_thread_seconds.clear();
    m_slots.clear();
    m_sort = ParallelRadixSort{};
    m_morton = setup.camera_paths && setup.morton;
    m_paths.clear();
    m_image.clear();
    m_rejected = 0;
    m_setup = setup;
    // camera and light paths' scramble seeds; no pass of this device runs now (wait_all above)
    rf_sobol_prepare_seeds(setup.seed, setup.seed ^ RF_LT_SEED_SALT);
    m_camera = camera;
    m_embree = std::make_unique<EmbreeScene>(scene);
    m_stats.build_seconds = m_embree->build_seconds();
    m_view = host_view(scene);
    m_view.engine = m_embree->engine();
    m_stats.scene_bytes = scene.device_bytes() + m_embree->bytes();
    m_stats.transfer = TransferMode::Auto;  // records are written in host memory: nothing moves
    m_slots.resize(static_cast<size_t>(setup.slots));
    for (Slot& s : m_slots) {
      s.records.resize(setup.batch);
      m_stats.staging_bytes += static_cast<size_t>(setup.batch) * sizeof(float4);
    }
    if (m_morton) {
      m_sort.reserve(setup.batch);
      m_stats.sampling_bytes += m_sort.bytes();
      int bits = 0;
      while ((1 << bits) < std::max(camera.width, camera.height)) ++bits;
      m_key_bits = std::max(2, 2 * bits);
    }
    if (setup.light_paths) {
      m_paths.resize(setup.batch);
      m_stats.sampling_bytes += static_cast<size_t>(setup.batch) * sizeof(RfLightPath);
    }
    m_chain = ChainState{};
    if (setup.chains > 0) {
      const size_t c = setup.chains, dims = setup.chain_dims, n = setup.chain_records;
      m_chain.pss_cur.resize(c * dims);
      m_chain.pss_prop.resize(c * dims);
      m_chain.recs_cur.resize(c * n);
      m_chain.recs_prop.resize(c * n);
      m_chain.value.resize(c);
      m_chain.depth.resize(c);
      m_chain.counters.resize(4 * c);
      m_chain.scratch.resize(static_cast<size_t>(setup.bootstrap_batch) * n);
      m_stats.sampling_bytes += m_chain.bytes();
    }
    if (setup.film == FilmMode::Device) {
      m_image.assign(static_cast<size_t>(camera.width) * camera.height * 4, 0.0f);
      m_stats.device_film_bytes = m_image.size() * sizeof(float);
    }
  }

  void camera_pass(int slot, const RfBatchParams& bp) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    const uint32_t* order = nullptr;
    if (bp.sorted != 0 && m_morton) {
      // the sample order of the batch: Morton codes of the samples' pixels, sorted (DESIGN M7)
      submit(bp.count, "morton sort", [this, bp](uint32_t b, uint32_t e, int) {
        uint32_t *keys = m_sort.keys(), *vals = m_sort.vals();
        for (uint32_t j = b; j < e; ++j) {
          float2 pos =
              image_position(bp.index_base + j, m_setup.seed, bp.random_image, m_camera.width, m_camera.height);
          keys[j] = morton_encode(image_pixel(pos.x, m_camera.width), image_pixel(pos.y, m_camera.height));
          vals[j] = j;
        }
      });
      // the sort's jobs come after the keys' and before the paths' (the queue's order); the
      // next batch's keys and sort, queued perhaps before these ran, overwrite the pairs only
      // after this batch's paths have read them
      order = m_sort.sort(bp.count, m_key_bits, [this](uint32_t count, uint32_t grain, auto body) {
        submit(
            count, "morton sort", [body](uint32_t b, uint32_t e, int) { body(b, e); }, grain);
      });
    }
    const char* stage = bp.mis ? "ibpt camera paths" : "pt paths";
    s.ticket = submit(bp.count, stage, [this, bp, order, &s](uint32_t b, uint32_t e, int thread) {
      for (uint32_t w = b; w < e; w += kWave) trace_camera_paths(bp, order, s, w, std::min(e, w + kWave), thread);
      consume(s, b, e);
    });
  }

  void light_pass(int slot, const RfBatchParams& bp) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    const int flag = bp.bounce % RF_ALIVE_SLOTS;
    const bool start = bp.bounce == 0;
    // The flag holds the ticket of the last job that saw a path alive, so it needs no reset
    // (jobs run one after the other: an older job never writes after a newer one).
    const uint64_t ticket = m_last_ticket + 1;  // the ticket this pass's job gets
    m_job_of_flag[flag] = ticket;
    s.ticket = submit(bp.count, start ? "light path start" : "light path bounces",
                      [this, bp, start, flag, ticket, &s](uint32_t b, uint32_t e, int thread) {
                        bool alive = false;
                        for (uint32_t w = b; w < e; w += kWave)
                          alive = light_path_stage(bp, start, s, w, std::min(e, w + kWave), thread) || alive;
                        if (alive) m_alive[flag].store(ticket, std::memory_order_relaxed);
                        consume(s, b, e);
                      });
  }

  void chain_bootstrap(const RfBatchParams& bp, const RfChainParams& cp, float* values) override {
    const RfChainRender r = mlt_chain_render(bp);
    m_queue.wait(submit(cp.count, "mlt bootstrap", [this, bp, cp, r, values](uint32_t b, uint32_t e, int) {
      for (uint32_t j = b; j < e; ++j)
        values[j] = mlt_bootstrap_item(&m_view, &m_camera, r, bp.seed, &cp, bp.index_base + j,
                                       m_chain.scratch.data() + static_cast<size_t>(j) * cp.records);
    }));
  }

  void chain_start(const RfBatchParams& bp, const RfChainParams& cp, const uint64_t* start,
                   const int32_t* depth) override {
    const RfChainRender r = mlt_chain_render(bp);
    std::copy(depth, depth + cp.chains, m_chain.depth.begin());
    m_queue.wait(submit(cp.chains, "mlt chain start", [this, bp, cp, r, start](uint32_t b, uint32_t e, int) {
      for (uint32_t c = b; c < e; ++c)
        mlt_start_chain(&m_view, &m_camera, r, bp.seed, &cp, c, start[c], m_chain.depth[c], m_chain.pss_cur.data(),
                        m_chain.recs_cur.data(), m_chain.value.data(), m_chain.counters.data());
    }));
  }

  void chain_step(int slot, const RfBatchParams& bp, const RfChainParams& cp) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    const RfChainRender r = mlt_chain_render(bp);
    const uint32_t per_chain = 2 * cp.records * cp.steps;
    s.ticket = submit(
        cp.chains, cp.mmlt ? "mmlt steps" : "pssmlt steps",
        [this, bp, cp, r, per_chain, &s](uint32_t b, uint32_t e, int) {
          for (uint32_t c = b; c < e; ++c)
            mlt_run_chain(&m_view, &m_camera, r, bp.seed, &cp, c, m_chain.pss_cur.data(), m_chain.pss_prop.data(),
                          m_chain.recs_cur.data(), m_chain.recs_prop.data(), m_chain.value.data(), m_chain.depth.data(),
                          m_chain.counters.data(), s.records.data());
          consume(s, b * per_chain, e * per_chain);
        },
        std::max<uint32_t>(1, kGrain / cp.steps));  // a chain's item is cp.steps paths
  }

  ChainCounters chain_counters() override {
    m_queue.wait_all();
    return sum_chain_counters(m_chain.counters.data(), m_chain.counters.size() / 4);
  }

  ChainSnapshot chain_snapshot() override {
    m_queue.wait_all();
    return ChainSnapshot{m_chain.pss_cur, m_chain.recs_cur, m_chain.value, m_chain.depth, m_chain.counters};
  }

  void chain_restore(const ChainSnapshot& state) override {
    m_queue.wait_all();
    check_snapshot_sizes(state, m_setup);
    m_chain.pss_cur = state.samples;
    m_chain.recs_cur = state.records;
    m_chain.value = state.values;
    m_chain.depth = state.depths;
    m_chain.counters = state.counters;
  }

  bool light_paths_alive(int bounce) override {
    const int flag = bounce % RF_ALIVE_SLOTS;
    m_queue.wait(m_job_of_flag[flag]);
    return m_alive[flag].load(std::memory_order_relaxed) == m_job_of_flag[flag];
  }

  const float4* wait_records(int slot, uint32_t count) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    m_queue.wait(s.ticket);
    if (m_setup.film != FilmMode::Host || count == 0) return nullptr;
    return s.records.data();
  }

  void release(int) override {}

  void end(Film& film) override {
    m_queue.wait_all();
    if (m_setup.film != FilmMode::Device) return;
    m_stats.device_film_rejected = m_rejected.load();
    film.add_image(m_image.data());
  }

  DeviceStats stats() const override {
    std::lock_guard<std::mutex> lock(m_stats_mutex);
    DeviceStats st = m_stats;
    st.device_seconds = 0;
    st.stage_seconds.clear();
    for (const auto& [stage, thread_seconds] : m_thread_seconds) {
      const double t = thread_seconds / m_queue.threads();  // the pass's time on all threads
      st.add_stage(stage, t);
      st.device_seconds += t;
    }
    return st;
  }

 private:
  struct Slot {
    std::vector<float4> records;
    uint64_t ticket = 0;
  };
  // A worker's wavefront state (trace_camera_paths, light_path_stage), on the heap: as
  // thread_local it made LeakSanitizer's tracer crash at exit in the sanitizer build.
  struct CameraWave {
    RfPtPath path[kWave];
    RfSampler smp[kWave];
    RfCameraRay ray[kWave];
    uint32_t live[kWave];  // the paths still tracing, then those with a shadow ray
    float3 o[kWave], d[kWave];
    float tmin[kWave], tmax[kWave];
    RfHit hit[kWave];
  };
  struct LightWave {
    uint32_t live[kWave];
    RfSampler smp[kWave];
    RfLtConnection conn[kWave];
    float3 o[kWave], d[kWave];
    float tmin[kWave], tmax[kWave];
    RfHit hit[kWave];
  };
  struct Waves {
    CameraWave camera;
    LightWave light;
  };
  // The chains' state (rf_mlt.h): primary samples and records of the current and the proposed
  // state, the current contribution, the path length (MMLT), four acceptance counters.
  struct ChainState {
    std::vector<float> pss_cur, pss_prop, value;
    std::vector<float4> recs_cur, recs_prop, scratch;  // scratch: the bootstrap items' records
    std::vector<int32_t> depth;
    std::vector<uint32_t> counters;
    size_t bytes() const {
      return (pss_cur.size() + pss_prop.size() + value.size()) * sizeof(float) +
             (recs_cur.size() + recs_prop.size() + scratch.size()) * sizeof(float4) + depth.size() * sizeof(int32_t) +
             counters.size() * sizeof(uint32_t);
    }
  };

  // The camera paths of batch items [b, e) (at most kWave) as a wavefront: rf_pt.h's stages
  // over all of them, each stage's rays (closest hits, then the light samples' shadow rays)
  // traced together as Embree packets. The paths move in step (every live path has traced as
  // many segments), so one stage's queries share their kind. Records as pt_sample's.
  // flatten: the sampler, camera-ray and record helpers inlined (0.5 % of pt's cycles)
  RF_FLATTEN void trace_camera_paths(const RfBatchParams& bp, const uint32_t* order, Slot& s, uint32_t b, uint32_t e,
                                     int thread) {
    CameraWave& wv = m_waves[static_cast<size_t>(thread)]->camera;
    const uint32_t n = e - b;
    uint32_t live = 0;
    for (uint32_t k = 0; k < n; ++k) {
      const uint32_t local = order ? order[b + k] : b + k;
      wv.smp[k] = sampler_make(bp.index_base + local, bp.seed, RF_PT_FIRST_DIM);
      const float2 pos = image_position_of(&wv.smp[k], bp.random_image, m_camera.width, m_camera.height);
      wv.ray[k] = pt_camera_ray(&m_camera, pos, &wv.smp[k]);
      wv.path[k] = pt_path_begin(wv.ray[k].o, wv.ray[k].d);
      if (bp.max_depth > 0) wv.live[live++] = k;
    }
    while (live > 0) {
      const bool skip = pt_path_skips_emitters(&wv.path[wv.live[0]], bp.hide_emitters);
      for (uint32_t i = 0; i < live; ++i) {
        const RfPtPath& p = wv.path[wv.live[i]];
        const float2 seg = pt_path_segment(&m_camera, &p);
        wv.o[i] = p.o, wv.d[i] = p.d, wv.tmin[i] = seg.x, wv.tmax[i] = seg.y;
      }
      m_embree->query(live, wv.o, wv.d, wv.tmin, wv.tmax, false, skip, wv.hit);
      for (uint32_t i = 0; i < live; ++i) pt_path_expect(&wv.path[wv.live[i]], &wv.smp[wv.live[i]]);
      uint32_t shadows = 0;
      for (uint32_t i = 0; i < live; ++i) {
        RfPtPath& p = wv.path[wv.live[i]];
        if (bp.mis)
          camera_vertex<1>(&m_view, &m_camera, wv.hit[i], &p, &wv.smp[wv.live[i]], bp.max_depth, bp.rr_depth,
                           bp.hide_emitters);
        else
          camera_vertex<0>(&m_view, &m_camera, wv.hit[i], &p, &wv.smp[wv.live[i]], bp.max_depth, bp.rr_depth,
                           bp.hide_emitters);
        if (p.shadow) {
          wv.o[shadows] = p.shadow_o, wv.d[shadows] = p.shadow_d, wv.tmin[shadows] = 0.0f;
          wv.tmax[shadows] = p.shadow_len;
          wv.live[shadows++] = wv.live[i];  // i >= shadows: the entry is read before it is overwritten
        }
      }
      // the live list now begins with the paths that have a shadow ray; rebuild it after
      m_embree->query(shadows, wv.o, wv.d, wv.tmin, wv.tmax, true, false, wv.hit);
      for (uint32_t i = 0; i < shadows; ++i) pt_path_shadow(&wv.path[wv.live[i]], wv.hit[i].tri >= 0);
      live = 0;
      for (uint32_t k = 0; k < n; ++k)
        if (wv.path[k].alive) wv.live[live++] = k;
    }
    for (uint32_t k = 0; k < n; ++k) s.records[b + k] = pt_record(wv.path[k].L, wv.ray[k]);
  }

  // The start (bounce 0) or one bounce of light paths [b, e) (at most kWave): a bounce's rays
  // as Embree packets, rf_lt.h's stage for each path, then the camera connections' visibility
  // as packets. Records as lt_start's and lt_bounce's; returns whether a path is still alive.
  RF_FLATTEN bool light_path_stage(const RfBatchParams& bp, bool start, Slot& s, uint32_t b, uint32_t e, int thread) {
    LightWave& wv = m_waves[static_cast<size_t>(thread)]->light;
    uint32_t live = 0;
    for (uint32_t j = b; j < e; ++j) {
      s.records[j] = record_empty();
      const RfLightPath& st = m_paths[j];
      if (!start && !st.alive) continue;
      if (!start) wv.o[live] = f4_xyz(st.o), wv.d[live] = f4_xyz(st.d), wv.tmin[live] = 0.0f, wv.tmax[live] = RF_INF;
      wv.live[live++] = j;
    }
    if (!start) m_embree->query(live, wv.o, wv.d, wv.tmin, wv.tmax, false, false, wv.hit);
    for (uint32_t i = 0; i < live; ++i) {
      const uint32_t j = wv.live[i];
      if (start) {
        wv.smp[i] = lt_sampler(bp.index_base + j, bp.seed);
        lt_start_expect(&wv.smp[i]);
      } else {
        wv.smp[i] = lt_sampler(m_paths[j].index, bp.seed);
        lt_vertex_expect(&m_paths[j], &wv.smp[i]);
      }
    }
    uint32_t conns = 0;
    bool alive = false;
    for (uint32_t i = 0; i < live; ++i) {
      const uint32_t j = wv.live[i];
      RfLightPath& st = m_paths[j];
      RfLtConnection& c = wv.conn[conns];
      if (bp.mis)
        light_vertex<1>(&m_view, &m_camera, &wv.smp[i], bp.max_depth, bp.rr_depth, bp.hide_emitters, start, &st,
                        wv.hit[i], &c);
      else
        light_vertex<0>(&m_view, &m_camera, &wv.smp[i], bp.max_depth, bp.rr_depth, bp.hide_emitters, start, &st,
                        wv.hit[i], &c);
      alive = alive || st.alive;
      if (!c.pending) continue;
      wv.o[conns] = c.o, wv.d[conns] = c.d, wv.tmin[conns] = c.tmin, wv.tmax[conns] = c.tmax;
      wv.live[conns++] = j;  // conns <= i: entry i is read before it is overwritten
    }
    m_embree->query(conns, wv.o, wv.d, wv.tmin, wv.tmax, true, bp.hide_emitters != 0, wv.hit);
    for (uint32_t i = 0; i < conns; ++i) s.records[wv.live[i]] = lt_connection_record(&wv.conn[i], wv.hit[i].tri >= 0);
    return alive;
  }

  // Queues a job and times its chunks by stage; returns its ticket.
  template <typename F>
  uint64_t submit(uint32_t n, const char* stage, F body, uint32_t grain = kGrain) {
    auto timed = [this, stage, body](uint32_t b, uint32_t e, int thread) {
      auto t0 = std::chrono::steady_clock::now();
      body(b, e, thread);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(m_stats_mutex);
      add_thread_seconds(stage, t);
    };
    m_last_ticket = m_queue.submit(n, grain, timed);
    return m_last_ticket;
  }

  void add_thread_seconds(const char* stage, double t) {
    for (auto& kv : m_thread_seconds)
      if (std::strcmp(kv.first, stage) == 0) {
        kv.second += t;
        return;
      }
    m_thread_seconds.emplace_back(stage, t);
  }

  // What the film mode does with a chunk of fresh records: --film device adds them into the
  // device image here (the atomic baseline), host leaves them for the pipeline, discard drops
  // them.
  void consume(Slot& s, uint32_t b, uint32_t e) {
    if (m_setup.film != FilmMode::Device) return;
    const int w = m_camera.width, h = m_camera.height;
    for (uint32_t j = b; j < e; ++j) {
      const float4 r = s.records[j];
      const uint bits = record_bits(r);
      if (bits == RF_RECORD_EMPTY_BITS) continue;
      if (!record_addable(r, w, h)) {
        m_rejected.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      const uint x = record_pixel_x(bits), y = record_pixel_y(bits);
      float* px = &m_image[4 * (static_cast<size_t>(y) * w + x)];
      std::atomic_ref<float>(px[0]).fetch_add(r.x, std::memory_order_relaxed);
      std::atomic_ref<float>(px[1]).fetch_add(r.y, std::memory_order_relaxed);
      std::atomic_ref<float>(px[2]).fetch_add(r.z, std::memory_order_relaxed);
    }
  }

  DeviceDesc m_desc;
  WorkQueue m_queue;
  PassSetup m_setup;
  RfCamera m_camera{};
  std::unique_ptr<EmbreeScene> m_embree;
  RfSceneView m_view{};
  std::vector<Slot> m_slots;
  bool m_morton = false;     // camera paths in the Morton order of their pixels
  ParallelRadixSort m_sort;  // that order, a batch at a time
  int m_key_bits = 2;
  std::vector<RfLightPath> m_paths;
  std::vector<std::unique_ptr<Waves>> m_waves;  // one per worker thread
  ChainState m_chain;
  std::atomic<uint64_t> m_alive[RF_ALIVE_SLOTS] = {};
  uint64_t m_job_of_flag[RF_ALIVE_SLOTS] = {};
  uint64_t m_last_ticket = 0;
  std::vector<float> m_image;
  std::atomic<uint64_t> m_rejected{0};
  mutable std::mutex m_stats_mutex;
  std::vector<std::pair<const char*, double>> m_thread_seconds;
  DeviceStats m_stats;
};

}  // namespace

DeviceDesc describe_native_device(int threads) {
  DeviceDesc d;
  d.kind = "native";
  const int n = threads > 0 ? threads : hardware_threads();
  d.name = "cpu: " + cpu_model();
  d.platform = "rayfilm native";
  d.own_ray_engine = true;
  d.type = "CPU";
  d.compute_units = static_cast<unsigned>(n);
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  d.global_mem = pages > 0 && page > 0 ? static_cast<uint64_t>(pages) * static_cast<uint64_t>(page) : 0;
  d.max_alloc = d.global_mem;
  d.details = std::string("shared kernels compiled for ") + instruction_set() + ", Embree " + RTC_VERSION_STRING;
  return d;
}

std::unique_ptr<Backend> make_native_backend(const DeviceDesc& desc, int threads) {
  return std::make_unique<NativeBackend>(desc, threads > 0 ? threads : hardware_threads());
}

}  // namespace rf
