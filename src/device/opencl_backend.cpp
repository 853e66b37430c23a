#include "device/opencl_backend.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "device/opencl_scene.h"
#include "device/opencl_sort.h"
#include "device/program.h"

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
    if (setup.ordered) {
      m_sorter = std::make_unique<MortonSorter>(m_ctx, m_prog.get(), setup.batch, camera.width, camera.height);
      m_stats.sampling_bytes += m_sorter->bytes();
    }
    m_placeholder = m_ctx.create_buffer(16, CL_MEM_READ_WRITE, nullptr, "argument placeholder");
    m_alive = m_ctx.create_buffer(RF_ALIVE_SLOTS * sizeof(cl_uint), CL_MEM_READ_WRITE, nullptr, "alive flags");
    for (const StateBuffer& b : setup.state) {
      if (m_state.count(b.name)) throw std::invalid_argument("state buffer \"" + b.name + "\" declared twice");
      m_state[b.name] = {m_ctx.create_buffer(std::max<size_t>(b.bytes, 16), CL_MEM_READ_WRITE, nullptr, b.name.c_str()),
                         b.bytes};
      m_stats.sampling_bytes += b.bytes;
    }
    for (const PassDecl& p : setup.passes) {
      Pass k{create_kernel(m_prog.get(), p.kernel.c_str()), {}};
      for (const std::string& name : p.state) k.state.push_back(state(name).mem.get());
      m_passes.push_back(std::move(k));
    }
  }

  void launch(const Launch& l) override {
    RF_CHECK(l.pass >= 0 && static_cast<size_t>(l.pass) < m_passes.size());
    RF_CHECK(l.slot < 0 || (l.slot < static_cast<int>(m_slots.size()) && l.records <= m_setup.batch));
    RF_CHECK(!l.ordered || l.items <= m_setup.batch);
    const PassDecl& decl = m_setup.passes.at(static_cast<size_t>(l.pass));
    cl_kernel k = m_passes[static_cast<size_t>(l.pass)].kernel.get();
    Slot* s = l.slot >= 0 ? &m_slots.at(static_cast<size_t>(l.slot)) : nullptr;
    StageEvents& events = s ? s->kernels : m_unslotted;
    cl_mem order = m_placeholder.get();
    if (l.ordered && m_sorter)
      order = m_sorter->sort(l.bp.index_base, l.items, m_setup.seed, l.bp.random_image, m_camera.width,
                             m_camera.height, events);
    const int flag = l.bp.bounce % RF_ALIVE_SLOTS;
    cl_mem flags = m_alive.get(), rec = s ? s->dev.get() : m_placeholder.get();
    if (l.alive) {
      wait_event(m_alive_read[flag]);  // the flag's last value is on the host before it is reset
      const cl_uint zero = 0u;
      RF_CL_CHECK(clEnqueueFillBuffer(m_ctx.compute(), flags, &zero, sizeof(zero), flag * sizeof(cl_uint),
                                      sizeof(cl_uint), 0, nullptr, nullptr));
    }
    const DeviceScene& d = *m_scene;
    cl_mem nodes = d.nodes.get(), tris = d.tris.get(), normals = d.normals.get(), mats = d.materials.get(),
           lights = d.lights.get(), uvs = d.uvs.get(), texs = d.textures.get(), data = d.data.get();
    set_args(k, nodes, tris, normals, mats, lights, uvs, texs, data, m_camera, l.bp, l.cp, order, rec, flags);
    cl_uint arg = kFirstStateArg;
    for (cl_mem m : m_passes[static_cast<size_t>(l.pass)].state) set_arg(k, arg++, m);
    // A CPU device runs few chains, many steps each (render/markov.h): left to itself, PoCL puts
    // 128 work-items in one group, on one core. Groups of a power of two that divides the items,
    // 4 per compute unit or more.
    uint32_t local = 0;
    if (l.spread && !m_desc.is_gpu) {
      const uint32_t per_group = l.items / (4 * std::max(1u, m_desc.compute_units));
      local = 1;
      while (local * 2 <= per_group && l.items % (local * 2) == 0) local *= 2;
    }
    enqueue(k, l.items, events, decl.stage.c_str(), local);
    if (l.alive)
      RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), flags, CL_FALSE, flag * sizeof(cl_uint), sizeof(cl_uint),
                                      &m_alive_host[flag], 0, nullptr, m_alive_read[flag].out()));
    if (s)
      move_records(*s, l.records);
    else
      RF_CL_CHECK(clFlush(m_ctx.compute()));
  }

  void read_state(const std::string& name, void* to, size_t bytes) override {
    const State& st = state(name);
    if (bytes > st.bytes) throw std::logic_error("read_state: " + name + " is smaller than asked");
    if (bytes > 0)
      RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), st.mem.get(), CL_TRUE, 0, bytes, to, 0, nullptr, nullptr));
    account(m_unslotted);
  }

  void write_state(const std::string& name, const void* from, size_t bytes) override {
    const State& st = state(name);
    if (bytes > st.bytes) throw std::logic_error("write_state: " + name + " is smaller than asked");
    if (bytes > 0)
      RF_CL_CHECK(clEnqueueWriteBuffer(m_ctx.compute(), st.mem.get(), CL_TRUE, 0, bytes, from, 0, nullptr, nullptr));
  }

  bool alive(int bounce) override {
    const int flag = bounce % RF_ALIVE_SLOTS;
    wait_event(m_alive_read[flag]);
    return m_alive_host[flag] != 0u;
  }

  const float4* wait_records(int slot, uint32_t count) override {
    Slot& s = m_slots[static_cast<size_t>(slot)];
    cl_event wait = s.ready ? s.ready.get() : (s.kernels.empty() ? nullptr : s.kernels.back().event.get());
    if (wait) RF_CL_CHECK(clWaitForEvents(1, &wait));
    account(s.kernels);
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

  std::vector<float> end() override {
    for (Event& e : m_alive_read) wait_event(e);
    RF_CL_CHECK(clFinish(m_ctx.compute()));
    account(m_unslotted);
    if (m_setup.film != FilmMode::Device) return {};
    cl_uint rejected = 0;
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_rejected.get(), CL_TRUE, 0, sizeof(rejected), &rejected, 0,
                                    nullptr, nullptr));
    m_stats.device_film_rejected = rejected;
    std::vector<float> img(static_cast<size_t>(m_camera.width) * m_camera.height * 4);
    auto tc = std::chrono::steady_clock::now();
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_image.get(), CL_TRUE, 0, img.size() * sizeof(float), img.data(),
                                    0, nullptr, nullptr));
    m_stats.copy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
    return img;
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

  struct State {
    Mem mem;
    size_t bytes = 0;
  };
  struct Pass {
    Kernel kernel;
    std::vector<cl_mem> state;  // the buffers it binds, in its declaration's order
  };
  // RF_PASS_ARGS (rf_scene_args.cl) are arguments 0 to 13; the state buffers follow.
  static constexpr cl_uint kFirstStateArg = 14;

  const State& state(const std::string& name) const {
    auto it = m_state.find(name);
    if (it == m_state.end()) throw std::invalid_argument("no state buffer \"" + name + "\" was declared");
    return it->second;
  }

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
    m_unslotted.clear();
    m_passes.clear();
    m_state.clear();
    m_alive.reset();
    m_placeholder.reset();
    m_image.reset();
    m_rejected.reset();
  }

  template <typename T>
  static void set_arg(cl_kernel k, cl_uint i, const T& v) {
    RF_CL_CHECK(clSetKernelArg(k, i, sizeof(v), &v));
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
  std::vector<Pass> m_passes;                // PassSetup::passes' kernels
  std::map<std::string, State> m_state;      // the declared state buffers
  StageEvents m_unslotted;                   // kernels of passes that write no records, not yet timed
  Kernel m_add;                              // the device film's baseline
  Mem m_placeholder, m_alive, m_image, m_rejected;
  // The passes' alive flags (rf_types.h, RF_ALIVE_SLOTS), read back asynchronously.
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
