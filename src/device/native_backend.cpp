#include "device/native_backend.h"

#include <embree3/rtcore.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "device/embree_scene.h"
#include "device/native_passes.h"
#include "shared/rf_scene_view.h"
#include "shared/rf_morton.h"
#include "shared/rf_record.h"
#include "shared/rf_sobol.h"
#include "util/cpus.h"
#include "util/parallel_radix.h"
#include "util/work_queue.h"

namespace rf {
namespace {

// Items per chunk a thread takes: small enough to balance the threads' load at the end of a
// pass, large enough that taking one costs nothing against tracing it.
constexpr uint32_t kGrain = 256;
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

class NativeBackend final : public Backend {
 public:
  NativeBackend(const DeviceDesc& desc, int threads)
      : m_desc(desc), m_queue(threads, "the native device's workers"), m_scratch(m_queue.threads()) {}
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
    m_morton = setup.ordered;
    m_state.clear();
    m_passes.clear();
    m_image.clear();
    m_rejected = 0;
    m_setup = setup;
    // the declared samplers' scramble seeds, this render's own (no pass runs now: wait_all above)
    const uint32_t first = setup.sampler_seeds.empty() ? setup.seed : setup.sampler_seeds[0];
    sobol_prepare_seeds(m_sobol.get(), first, setup.sampler_seeds.size() > 1 ? setup.sampler_seeds[1] : first);
    m_camera = camera;
    m_embree = std::make_unique<EmbreeScene>(scene);
    m_stats.build_seconds = m_embree->build_seconds();
    m_view = host_view(scene);
    m_view.engine = m_embree->engine();
    m_view.sobol = m_sobol.get();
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
    for (const StateBuffer& b : setup.state) {
      if (m_state.count(b.name)) throw std::invalid_argument("state buffer \"" + b.name + "\" declared twice");
      // 16-byte units: the buffers hold float4s among others
      m_state[b.name].assign((b.bytes + sizeof(float4) - 1) / sizeof(float4), float4{});
      m_stats.sampling_bytes += b.bytes;
    }
    for (const PassDecl& p : setup.passes) {
      Pass pass{find_native_pass(p.kernel), {}};
      if (!pass.fn) throw std::invalid_argument("the native device has no pass " + p.kernel);
      for (const std::string& name : p.state) pass.state.push_back(state(name).data());
      m_passes.push_back(std::move(pass));
    }
    if (setup.film == FilmMode::Device) {
      m_image.assign(static_cast<size_t>(camera.width) * camera.height * 4, 0.0f);
      m_stats.device_film_bytes = m_image.size() * sizeof(float);
    }
  }

  void launch(const Launch& l) override {
    RF_CHECK(l.pass >= 0 && static_cast<size_t>(l.pass) < m_passes.size());
    RF_CHECK(l.slot < 0 || (l.slot < static_cast<int>(m_slots.size()) && l.records <= m_setup.batch));
    RF_CHECK(!l.ordered || l.items <= m_setup.batch);
    const PassDecl& decl = m_setup.passes.at(static_cast<size_t>(l.pass));
    const Pass& pass = m_passes[static_cast<size_t>(l.pass)];
    Slot* s = l.slot >= 0 ? &m_slots.at(static_cast<size_t>(l.slot)) : nullptr;
    const uint32_t* order = nullptr;
    if (l.ordered && m_morton) {
      // the items' order: Morton codes of the samples' pixels, sorted (docs/design.md M7)
      const RfBatchParams bp = l.bp;
      submit(l.items, "morton sort", [this, bp](uint32_t b, uint32_t e, int) {
        uint32_t *keys = m_sort.keys(), *vals = m_sort.vals();
        for (uint32_t j = b; j < e; ++j) {
          // the image position as image_position() gives it, with the render's prepared seeds
          RfSampler smp = scene_sampler(&m_view, bp.index_base + j, m_setup.seed, 0u);
          const float2 pos = image_position_of(&smp, bp.random_image, m_camera.width, m_camera.height);
          keys[j] = morton_encode(image_pixel(pos.x, m_camera.width), image_pixel(pos.y, m_camera.height));
          vals[j] = j;
        }
      });
      // the sort's jobs come after the keys' and before the pass's (the queue's order); the
      // next launch's keys and sort, queued perhaps before these ran, overwrite the pairs only
      // after this pass has read them
      order = m_sort.sort(l.items, m_key_bits, [this](uint32_t count, uint32_t grain, auto body) {
        submit(
            count, "morton sort", [body](uint32_t b, uint32_t e, int) { body(b, e); }, grain);
      });
    }
    // A launch's arguments live in the job (a copy) as long as it runs.
    auto job = std::make_shared<Job>();
    job->launch = l;
    job->args.view = &m_view;
    job->args.camera = &m_camera;
    job->args.rays = m_embree.get();
    job->args.order = order;
    job->args.records = s ? s->records.data() : nullptr;
    job->args.state = &pass.state;
    job->args.scratch = &m_scratch;
    job->args.launch = &job->launch;
    const uint32_t records_per_item = s && l.items ? l.records / l.items : 0;
    const int flag = l.bp.bounce % RF_ALIVE_SLOTS;
    // The flag holds the ticket of the last job that saw an item alive, so it needs no reset
    // (jobs run one after the other: an older job never writes after a newer one).
    const uint64_t ticket = m_last_ticket + 1;  // the ticket this pass's job gets
    if (l.alive) m_job_of_flag[flag] = ticket;
    const NativePassFn fn = pass.fn;
    const bool raises = l.alive;
    const uint64_t t = submit(
        l.items, decl.stage.c_str(),
        [this, job, fn, s, records_per_item, raises, flag, ticket](uint32_t b, uint32_t e, int thread) {
          const bool alive = fn(job->args, b, e, thread);
          if (raises && alive) m_alive[flag].store(ticket, std::memory_order_relaxed);
          if (s) consume(*s, b * records_per_item, e * records_per_item);
        },
        std::max<uint32_t>(1, kGrain / std::max(1u, l.item_samples)));
    if (s) s->ticket = t;
  }

  void read_state(const std::string& name, void* to, size_t bytes) override {
    m_queue.wait_all();
    const std::vector<float4>& v = state(name);
    if (bytes > v.size() * sizeof(float4)) throw std::logic_error("read_state: " + name + " is smaller than asked");
    if (bytes > 0) std::memcpy(to, v.data(), bytes);
  }

  void write_state(const std::string& name, const void* from, size_t bytes) override {
    m_queue.wait_all();
    std::vector<float4>& v = state(name);
    if (bytes > v.size() * sizeof(float4)) throw std::logic_error("write_state: " + name + " is smaller than asked");
    if (bytes > 0) std::memcpy(v.data(), from, bytes);
  }

  bool alive(int bounce) override {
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

  std::vector<float> end() override {
    m_queue.wait_all();
    if (m_setup.film != FilmMode::Device) return {};
    m_stats.device_film_rejected = m_rejected.load();
    return std::move(m_image);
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
  struct Pass {
    NativePassFn fn = nullptr;
    std::vector<void*> state;  // the buffers it binds, in its declaration's order
  };
  struct Job {
    Launch launch;
    NativePassArgs args;
  };
  std::vector<float4>& state(const std::string& name) {
    auto it = m_state.find(name);
    if (it == m_state.end()) throw std::invalid_argument("no state buffer \"" + name + "\" was declared");
    return it->second;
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
  std::unique_ptr<RfSobolSeeds> m_sobol = std::make_unique<RfSobolSeeds>();  // ~ 8 KiB: on the heap
  std::map<std::string, std::vector<float4>> m_state;  // the declared state buffers
  std::vector<Pass> m_passes;                          // PassSetup::passes' bodies
  NativeScratch m_scratch;                             // the workers' wavefront state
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
