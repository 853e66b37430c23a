#include "device/opencl_backend.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "device/opencl_scene.h"
#include "device/opencl_sort.h"
#include "device/program.h"
#include "film/film.h"

namespace rf {
namespace {

void wait_event(Event& e) {
  if (!e) return;
  cl_event h = e.get();
  RF_CL_CHECK(clWaitForEvents(1, &h));
  e.reset();
}

class OpenCLBackend final : public Backend {
 public:
  OpenCLBackend(const DeviceDesc& desc, const DeviceInfo& info) : m_desc(desc), m_ctx(info) {}
  ~OpenCLBackend() override { release_all(); }

  const DeviceDesc& desc() const override { return m_desc; }

  uint32_t default_batch(int slots) const override {
    const DeviceInfo& dev = m_ctx.info();
    const uint64_t max_by_staging = kMaxStagingBytes / (sizeof(float4) * static_cast<uint64_t>(std::max(1, slots)));
    const uint64_t want = static_cast<uint64_t>(std::max<cl_uint>(1, dev.compute_units)) * (dev.is_gpu ? 4096 : 32768);
    return pow2_floor(std::clamp<uint64_t>(want, 16384, max_by_staging));
  }

  void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) override {
    release_all();  // what an earlier render on this device left
    m_stats = DeviceStats{};
    m_setup = setup;
    m_camera = camera;
    const size_t image_bytes = static_cast<size_t>(camera.width) * camera.height * 4 * sizeof(float);
    if (setup.film == FilmMode::Device && image_bytes > m_ctx.info().max_alloc)
      throw std::invalid_argument("--film device: a " + std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height) + " image needs " + std::to_string(image_bytes >> 20) +
                                  " MiB of device memory, more than the device allows in one buffer (" +
                                  std::to_string(m_ctx.info().max_alloc >> 20) + " MiB); use --film host");
    ProgramStats ps;
    m_prog = build_program(m_ctx, "rf_render.cl", "", &ps);
    m_stats.build_seconds = ps.seconds;
    m_stats.from_cache = ps.from_cache;
    m_scene = std::make_unique<DeviceScene>(m_ctx, scene);
    m_stats.scene_bytes = m_scene->bytes;
    if (setup.film == FilmMode::Device) {
      m_image = m_ctx.create_buffer(image_bytes, CL_MEM_READ_WRITE, nullptr, "device film");
      const cl_float zero = 0.0f;
      RF_CL_CHECK(clEnqueueFillBuffer(m_ctx.compute(), m_image.get(), &zero, sizeof(zero), 0, image_bytes, 0, nullptr,
                                      nullptr));
      m_stats.device_film_bytes = image_bytes;
      m_add = create_kernel(m_prog.get(), "film_device_add");
      const cl_uint zero_u = 0;
      m_rejected =
          m_ctx.create_buffer(sizeof(cl_uint), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, &zero_u, "rejected count");
    }
    m_transfer = setup.transfer;
    if (m_transfer == TransferMode::Auto)
      m_transfer = m_ctx.info().host_unified_memory ? TransferMode::Map : TransferMode::Copy;
    m_stats.transfer = m_transfer;
    const size_t bytes = static_cast<size_t>(setup.batch) * sizeof(float4);
    m_slots.resize(static_cast<size_t>(setup.slots));
    for (Slot& s : m_slots) {
      if (setup.film == FilmMode::Host && m_transfer == TransferMode::Map) {
        s.dev = m_ctx.create_buffer(bytes, CL_MEM_WRITE_ONLY | CL_MEM_ALLOC_HOST_PTR, nullptr, "staging (mapped)");
      } else {
        s.dev = m_ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "staging");
        if (setup.film == FilmMode::Host) {
          s.pinned =
              m_ctx.create_buffer(bytes, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, nullptr, "staging (pinned host)");
          cl_int err = CL_SUCCESS;
          s.host =
              static_cast<float4*>(clEnqueueMapBuffer(m_ctx.transfer(), s.pinned.get(), CL_TRUE,
                                                      CL_MAP_WRITE | CL_MAP_READ, 0, bytes, 0, nullptr, nullptr, &err));
          RF_CL_CHECK_ERR(err, "clEnqueueMapBuffer(pinned staging)");
        }
      }
      m_stats.staging_bytes += bytes;
    }
    if (setup.camera_paths && setup.morton) {
      m_sorter = std::make_unique<MortonSorter>(m_ctx, m_prog.get(), setup.batch, camera.width, camera.height);
      m_stats.sampling_bytes += m_sorter->bytes();
    }
    m_no_order = m_ctx.create_buffer(16, CL_MEM_READ_ONLY, nullptr, "order placeholder");
    m_trace = create_kernel(m_prog.get(), "pt_trace");
    m_lt_start = create_kernel(m_prog.get(), "lt_start_kernel");
    m_lt_bounce = create_kernel(m_prog.get(), "lt_bounce_kernel");
    if (setup.light_paths) {
      m_paths = m_ctx.create_buffer(static_cast<size_t>(setup.batch) * sizeof(RfLightPath), CL_MEM_READ_WRITE, nullptr,
                                    "light path state");
      m_alive =
          m_ctx.create_buffer(RF_ALIVE_SLOTS * sizeof(cl_uint), CL_MEM_READ_WRITE, nullptr, "light path alive flags");
      m_stats.sampling_bytes +=
          static_cast<size_t>(setup.batch) * sizeof(RfLightPath) + RF_ALIVE_SLOTS * sizeof(cl_uint);
    }
    if (setup.chains > 0) {
      // The chains' state (rf_mlt.h): primary samples and records of the current and the
      // proposed state, the current contribution, the path length, four counters.
      const size_t c = setup.chains, dims = setup.chain_dims, n = setup.chain_records;
      auto make = [&](size_t bytes, const char* what) {
        m_stats.sampling_bytes += bytes;
        return m_ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, what);
      };
      m_pss_cur = make(c * dims * sizeof(cl_float), "chain primary samples");
      m_pss_prop = make(c * dims * sizeof(cl_float), "proposed primary samples");
      m_recs_cur = make(c * n * sizeof(float4), "chain records");
      m_recs_prop = make(c * n * sizeof(float4), "proposed records");
      m_chain_value = make(c * sizeof(cl_float), "chain contributions");
      m_chain_depth = make(c * sizeof(cl_int), "chain path lengths");
      m_counters = make(4 * c * sizeof(cl_uint), "chain acceptance counters");
      m_chain_start = make(c * sizeof(cl_ulong), "chain start samples");
      m_boot_scratch = make(setup.bootstrap_batch * n * sizeof(float4), "bootstrap records");
      m_boot_value = make(setup.bootstrap_batch * sizeof(cl_float), "bootstrap contributions");
      m_mlt_bootstrap = create_kernel(m_prog.get(), "mlt_bootstrap_kernel");
      m_mlt_start = create_kernel(m_prog.get(), "mlt_start_kernel");
      m_mlt_step = create_kernel(m_prog.get(), "mlt_step_kernel");
    }
  }

  void chain_bootstrap(const RfBatchParams& bp, const RfChainParams& cp, float* values) override {
    cl_mem scratch = m_boot_scratch.get(), out = m_boot_value.get();
    cl_kernel k = m_mlt_bootstrap.get();
    set_scene_args(k, bp);
    set_args_from(k, 10, cp, scratch, out);
    StageEvents ev;
    enqueue(k, cp.count, ev, "mlt bootstrap");
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), out, CL_TRUE, 0, cp.count * sizeof(cl_float), values, 0, nullptr,
                                    nullptr));
    account(ev);
  }

  void chain_start(const RfBatchParams& bp, const RfChainParams& cp, const uint64_t* start,
                   const int32_t* depth) override {
    static_assert(sizeof(cl_ulong) == sizeof(uint64_t) && sizeof(cl_int) == sizeof(int32_t));
    RF_CL_CHECK(clEnqueueWriteBuffer(m_ctx.compute(), m_chain_start.get(), CL_TRUE, 0, cp.chains * sizeof(cl_ulong),
                                     start, 0, nullptr, nullptr));
    RF_CL_CHECK(clEnqueueWriteBuffer(m_ctx.compute(), m_chain_depth.get(), CL_TRUE, 0, cp.chains * sizeof(cl_int),
                                     depth, 0, nullptr, nullptr));
    cl_mem st = m_chain_start.get(), dp = m_chain_depth.get(), pss = m_pss_cur.get(), recs = m_recs_cur.get(),
           val = m_chain_value.get(), cnt = m_counters.get();
    cl_kernel k = m_mlt_start.get();
    set_scene_args(k, bp);
    set_args_from(k, 10, cp, st, dp, pss, recs, val, cnt);
    StageEvents ev;
    enqueue(k, cp.chains, ev, "mlt chain start");
    wait_event(ev.back().event);
    account(ev);
  }

  void chain_step(int slot, const RfBatchParams& bp, const RfChainParams& cp) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    cl_mem pc = m_pss_cur.get(), pp = m_pss_prop.get(), rc = m_recs_cur.get(), rp = m_recs_prop.get(),
           val = m_chain_value.get(), dp = m_chain_depth.get(), cnt = m_counters.get(), rec = s.dev.get();
    cl_kernel k = m_mlt_step.get();
    set_scene_args(k, bp);
    set_args_from(k, 10, cp, pc, pp, rc, rp, val, dp, cnt, rec);
    // A CPU device runs few chains, many steps each (render/markov.h): left to itself, PoCL puts
    // 128 work-items in one group, on one core. Groups of a power of two that divides the chains,
    // 4 per compute unit or more.
    uint32_t local = 0;
    if (!m_desc.is_gpu) {
      const uint32_t per_group = cp.chains / (4 * std::max(1u, m_desc.compute_units));
      local = 1;
      while (local * 2 <= per_group && cp.chains % (local * 2) == 0) local *= 2;
    }
    enqueue(k, cp.chains, s.kernels, cp.mmlt ? "mmlt steps" : "pssmlt steps", local);
    move_records(s, cp.chains * 2 * cp.records * cp.steps);
  }

  ChainCounters chain_counters() override {
    if (!m_counters) return ChainCounters{};
    std::vector<cl_uint> v(4 * static_cast<size_t>(m_setup.chains));
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_counters.get(), CL_TRUE, 0, v.size() * sizeof(cl_uint), v.data(),
                                    0, nullptr, nullptr));
    return sum_chain_counters(v.data(), m_setup.chains);
  }

  ChainSnapshot chain_snapshot() override {
    const size_t c = m_setup.chains, dims = m_setup.chain_dims, n = m_setup.chain_records;
    ChainSnapshot st{std::vector<float>(c * dims), std::vector<float4>(c * n), std::vector<float>(c),
                     std::vector<int32_t>(c), std::vector<uint32_t>(4 * c)};
    auto read = [&](const Mem& m, void* to, size_t bytes) {
      RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m.get(), CL_TRUE, 0, bytes, to, 0, nullptr, nullptr));
    };
    read(m_pss_cur, st.samples.data(), st.samples.size() * sizeof(float));
    read(m_recs_cur, st.records.data(), st.records.size() * sizeof(float4));
    read(m_chain_value, st.values.data(), st.values.size() * sizeof(float));
    read(m_chain_depth, st.depths.data(), st.depths.size() * sizeof(int32_t));
    read(m_counters, st.counters.data(), st.counters.size() * sizeof(uint32_t));
    return st;
  }

  void chain_restore(const ChainSnapshot& st) override {
    check_snapshot_sizes(st, m_setup);
    auto write = [&](const Mem& m, const void* from, size_t bytes) {
      RF_CL_CHECK(clEnqueueWriteBuffer(m_ctx.compute(), m.get(), CL_TRUE, 0, bytes, from, 0, nullptr, nullptr));
    };
    write(m_pss_cur, st.samples.data(), st.samples.size() * sizeof(float));
    write(m_recs_cur, st.records.data(), st.records.size() * sizeof(float4));
    write(m_chain_value, st.values.data(), st.values.size() * sizeof(float));
    write(m_chain_depth, st.depths.data(), st.depths.size() * sizeof(int32_t));
    write(m_counters, st.counters.data(), st.counters.size() * sizeof(uint32_t));
  }

  void camera_pass(int slot, const RfBatchParams& bp) override {
    // Figure 3 of the paper: sort, trace whole paths, one record each.
    Slot& s = m_slots[static_cast<size_t>(slot)];
    cl_mem order = m_no_order.get();
    if (m_sorter)
      order = m_sorter->sort(bp.index_base, bp.count, m_setup.seed, bp.random_image, m_camera.width, m_camera.height,
                             s.kernels);
    cl_mem rec = s.dev.get();
    set_scene_args(m_trace.get(), bp);
    set_arg(m_trace.get(), 10, order);
    set_arg(m_trace.get(), 11, rec);
    enqueue(m_trace.get(), bp.count, s.kernels, bp.mis ? "ibpt camera paths" : "pt paths");
    move_records(s, bp.count);
  }

  void light_pass(int slot, const RfBatchParams& bp) override {
    // Figure 4: one kernel per bounce, each bounce's records in their own slot, so the records
    // of bounce k are moved while bounce k+1 computes.
    if (bp.bounce == 0)  // the flags of the previous batch are read before this one reuses them
      for (Event& e : m_alive_read) wait_event(e);
    Slot& s = m_slots[static_cast<size_t>(slot)];
    const int flag = bp.bounce % RF_ALIVE_SLOTS;
    const cl_uint zero = 0u;
    cl_mem flags = m_alive.get(), paths = m_paths.get(), rec = s.dev.get();
    RF_CL_CHECK(clEnqueueFillBuffer(m_ctx.compute(), flags, &zero, sizeof(zero), flag * sizeof(cl_uint),
                                    sizeof(cl_uint), 0, nullptr, nullptr));
    cl_kernel k = bp.bounce == 0 ? m_lt_start.get() : m_lt_bounce.get();
    set_scene_args(k, bp);
    set_arg(k, 10, paths);
    set_arg(k, 11, rec);
    set_arg(k, 12, flags);
    enqueue(k, bp.count, s.kernels, bp.bounce == 0 ? "light path start" : "light path bounces");
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), flags, CL_FALSE, flag * sizeof(cl_uint), sizeof(cl_uint),
                                    &m_alive_host[flag], 0, nullptr, m_alive_read[flag].out()));
    move_records(s, bp.count);
  }

  bool light_paths_alive(int bounce) override {
    const int flag = bounce % RF_ALIVE_SLOTS;
    wait_event(m_alive_read[flag]);
    return m_alive_host[flag] != 0u;
  }

  const float4* wait_records(int slot, uint32_t count) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    cl_event wait = s.ready ? s.ready.get() : (s.kernels.empty() ? nullptr : s.kernels.back().event.get());
    if (wait) RF_CL_CHECK(clWaitForEvents(1, &wait));
    for (const StageEvent& e : s.kernels) {
      const double t = event_seconds(e.event.get());
      m_stats.device_seconds += t;
      m_stats.add_stage(e.stage, t);
    }
    if (s.ready) m_stats.copy_seconds += event_seconds(s.ready.get());
    if (m_setup.film != FilmMode::Host || count == 0) return nullptr;
    return m_transfer == TransferMode::Copy ? s.host : s.mapped;
  }

  void release(int slot) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    if (s.mapped) {
      RF_CL_CHECK(clEnqueueUnmapMemObject(m_ctx.compute(), s.dev.get(), s.mapped, 0, nullptr, nullptr));
      s.mapped = nullptr;
    }
    s.kernels.clear();
    s.ready.reset();
  }

  void end(Film& film) override {
    for (Event& e : m_alive_read) wait_event(e);
    RF_CL_CHECK(clFinish(m_ctx.compute()));
    if (m_setup.film != FilmMode::Device) return;
    cl_uint rejected = 0;
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_rejected.get(), CL_TRUE, 0, sizeof(rejected), &rejected, 0,
                                    nullptr, nullptr));
    m_stats.device_film_rejected = rejected;
    std::vector<float> img(static_cast<size_t>(film.width()) * film.height() * 4);
    auto tc = std::chrono::steady_clock::now();
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_image.get(), CL_TRUE, 0, img.size() * sizeof(float), img.data(),
                                    0, nullptr, nullptr));
    film.add_image(img.data());
    m_stats.copy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  }

  DeviceStats stats() const override { return m_stats; }

 private:
  struct Slot {
    Mem dev;                 // what kernels write
    Mem pinned;              // copy mode: host-side destination
    float4* host = nullptr;  // copy mode: mapped pointer of `pinned`
    StageEvents kernels;     // the kernels writing the slot, last one last
    Event ready;             // the copy or map of the records finished
    float4* mapped = nullptr;
  };

  // Leaves no command in flight that references the render's buffers, and frees them.
  void release_all() {
    clFinish(m_ctx.compute());
    clFinish(m_ctx.transfer());
    for (Slot& s : m_slots)
      if (s.host) clEnqueueUnmapMemObject(m_ctx.transfer(), s.pinned.get(), s.host, 0, nullptr, nullptr);
    clFinish(m_ctx.transfer());
    m_slots.clear();
    m_sorter.reset();
    m_scene.reset();
    for (Event& e : m_alive_read) e.reset();
    m_paths.reset();
    m_alive.reset();
    m_image.reset();
    m_rejected.reset();
    for (Mem* m : {&m_pss_cur, &m_pss_prop, &m_recs_cur, &m_recs_prop, &m_chain_value, &m_chain_depth, &m_counters,
                   &m_chain_start, &m_boot_scratch, &m_boot_value})
      m->reset();
  }

  template <typename T>
  static void set_arg(cl_kernel k, cl_uint i, const T& v) {
    RF_CL_CHECK(clSetKernelArg(k, i, sizeof(v), &v));
  }
  // The arguments every integrator kernel starts with (RF_SCENE_ARGS, camera, batch).
  void set_scene_args(cl_kernel k, const RfBatchParams& bp) {
    const DeviceScene& d = *m_scene;
    cl_mem nodes = d.nodes.get(), tris = d.tris.get(), normals = d.normals.get(), mats = d.materials.get(),
           lights = d.lights.get(), uvs = d.uvs.get(), texs = d.textures.get(), data = d.data.get();
    set_args(k, nodes, tris, normals, mats, lights, uvs, texs, data, m_camera, bp);
  }
  // Arguments from index `first` on.
  template <typename... T>
  static void set_args_from(cl_kernel k, cl_uint first, const T&... v) {
    cl_uint i = first;
    (set_arg(k, i++, v), ...);
  }
  // Adds finished kernels' times to the stats (those outside a staging slot).
  void account(StageEvents& events) {
    for (const StageEvent& e : events) {
      const double t = event_seconds(e.event.get());
      m_stats.device_seconds += t;
      m_stats.add_stage(e.stage, t);
    }
    events.clear();
  }
  // `local` 0: groups of kGroupItems (enqueue_items); else groups of `local`, which divides n.
  void enqueue(cl_kernel k, uint32_t n, StageEvents& events, const char* stage, uint32_t local = 0) {
    Event e;
    if (local == 0) {
      enqueue_items(m_ctx.compute(), k, n, e.out());
    } else {
      size_t global = n, group = local;
      RF_CL_CHECK(clEnqueueNDRangeKernel(m_ctx.compute(), k, 1, nullptr, &global, &group, 0, nullptr, e.out()));
    }
    events.push_back({std::move(e), stage});
  }
  // After a slot's last kernel: start moving its records to the host (copy or map), or add
  // them into the device film (the atomic baseline), or nothing (discard).
  void move_records(Slot& s, uint32_t count) {
    cl_event done = s.kernels.empty() ? nullptr : s.kernels.back().event.get();
    const size_t bytes = static_cast<size_t>(count) * sizeof(float4);
    if (count > 0 && m_setup.film == FilmMode::Host && m_transfer == TransferMode::Copy) {
      RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.transfer(), s.dev.get(), CL_FALSE, 0, bytes, s.host, done ? 1 : 0,
                                      done ? &done : nullptr, s.ready.out()));
      RF_CL_CHECK(clFlush(m_ctx.transfer()));
    } else if (count > 0 && m_setup.film == FilmMode::Host) {
      cl_int err = CL_SUCCESS;
      s.mapped = static_cast<float4*>(clEnqueueMapBuffer(m_ctx.compute(), s.dev.get(), CL_FALSE, CL_MAP_READ, 0, bytes,
                                                         0, nullptr, s.ready.out(), &err));
      RF_CL_CHECK_ERR(err, "clEnqueueMapBuffer(staging)");
    } else if (count > 0 && m_setup.film == FilmMode::Device) {
      int w = m_camera.width, h = m_camera.height;
      cl_mem rec = s.dev.get(), img = m_image.get(), rej = m_rejected.get();
      set_args(m_add.get(), rec, count, w, h, img, rej);
      enqueue(m_add.get(), count, s.kernels, "device film add");
    }
    RF_CL_CHECK(clFlush(m_ctx.compute()));
  }

  DeviceDesc m_desc;
  DeviceContext m_ctx;
  PassSetup m_setup;
  RfCamera m_camera{};
  TransferMode m_transfer = TransferMode::Copy;
  DeviceStats m_stats;
  Program m_prog;
  std::unique_ptr<DeviceScene> m_scene;
  std::unique_ptr<MortonSorter> m_sorter;
  std::vector<Slot> m_slots;
  Kernel m_trace, m_lt_start, m_lt_bounce, m_add, m_mlt_bootstrap, m_mlt_start, m_mlt_step;
  Mem m_no_order, m_paths, m_alive, m_image, m_rejected;
  Mem m_pss_cur, m_pss_prop, m_recs_cur, m_recs_prop, m_chain_value, m_chain_depth, m_counters, m_chain_start;
  Mem m_boot_scratch, m_boot_value;
  // The light pass's alive flags (rf_types.h, RF_ALIVE_SLOTS), read back asynchronously.
  cl_uint m_alive_host[RF_ALIVE_SLOTS] = {};
  Event m_alive_read[RF_ALIVE_SLOTS];
};

}  // namespace

DeviceDesc describe_opencl_device(const DeviceInfo& d) {
  DeviceDesc o;
  o.kind = "opencl";
  o.name = d.name;
  o.platform = d.platform_name;
  o.type = d.type;
  o.compute_units = d.compute_units;
  o.global_mem = d.global_mem;
  o.max_alloc = d.max_alloc;
  o.is_gpu = d.is_gpu;
  o.opencl_index = d.index;
  o.details = d.version + ", driver " + d.driver + (d.host_unified_memory ? ", memory shared with the host" : "");
  return o;
}

std::unique_ptr<Backend> make_opencl_backend(const DeviceDesc& desc, const DeviceInfo& info) {
  return std::make_unique<OpenCLBackend>(desc, info);
}

}  // namespace rf
