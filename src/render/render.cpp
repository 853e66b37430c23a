#include "render/render.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

#include "device/program.h"
#include "render/device_scene.h"
#include "render/progress.h"
#include "shared/rf_types.h"

namespace rf {
namespace {

uint32_t pow2_floor(uint64_t v) {
  uint32_t p = 1;
  while (static_cast<uint64_t>(p) * 2 <= v && p < (1u << 31)) p *= 2;
  return p;
}

int ceil_log2(int v) {
  int m = 0;
  while ((1 << m) < v) ++m;
  return m;
}

// The device side of the Morton sort: buffers and kernels, reused batch after batch.
class MortonSorter {
 public:
  MortonSorter(DeviceContext& ctx, cl_program prog, uint32_t capacity, int width, int height)
      : m_ctx(ctx), m_capacity(capacity) {
    m_keys_k = create_kernel(prog, "camera_sample_keys");
    m_count_k = create_kernel(prog, "radix_count");
    m_scan_k = create_kernel(prog, "radix_scan");
    m_scatter_k = create_kernel(prog, "radix_scatter");
    const size_t bytes = static_cast<size_t>(capacity) * sizeof(cl_uint);
    for (int i = 0; i < 2; ++i) {
      m_keys[i] = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "sort keys");
      m_vals[i] = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "sort values");
    }
    m_max_blocks = std::max<uint32_t>(1, capacity / 256);
    m_max_blocks = std::min<uint32_t>(m_max_blocks, 4096);
    m_hist = ctx.create_buffer(16u * m_max_blocks * sizeof(cl_uint), CL_MEM_READ_WRITE, nullptr, "sort histogram");
    m_bytes = 4 * bytes + 16u * m_max_blocks * sizeof(cl_uint);
    m_key_bits = std::max(2, 2 * ceil_log2(std::max(width, height)));
    size_t max_wg = 1;
    RF_CL_CHECK(clGetDeviceInfo(ctx.info().id, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof(max_wg), &max_wg, nullptr));
    m_scan_local = std::min<size_t>(256, pow2_floor(max_wg));
  }
  size_t bytes() const { return m_bytes; }

  // Enqueues key generation and the sort of batch [base, base+count); returns the buffer
  // holding the sample order (local indices in Morton order).
  cl_mem sort(uint64_t base, uint32_t count, uint32_t seed, int random_image, int width, int height,
              StageEvents& events) {
    cl_command_queue q = m_ctx.compute();
    cl_ulong b = base;
    cl_mem k0 = m_keys[0].get(), v0 = m_vals[0].get();
    set_args(m_keys_k.get(), b, count, seed, random_image, width, height, k0, v0);
    enqueue(q, m_keys_k.get(), count, events);
    uint32_t blocks = std::min<uint32_t>(m_max_blocks, std::max<uint32_t>(1, count / 256));
    uint32_t block_size = (count + blocks - 1) / blocks;
    blocks = (count + block_size - 1) / block_size;
    cl_mem hist = m_hist.get();
    int cur = 0;
    for (int shift = 0; shift < m_key_bits; shift += 4) {
      cl_mem kin = m_keys[cur].get(), vin = m_vals[cur].get();
      cl_mem kout = m_keys[1 - cur].get(), vout = m_vals[1 - cur].get();
      cl_uint sh = static_cast<cl_uint>(shift);
      set_args(m_count_k.get(), kin, count, block_size, blocks, sh, hist);
      enqueue(q, m_count_k.get(), blocks, events);
      cl_uint n = 16u * blocks;
      set_args(m_scan_k.get(), hist, n);
      set_local_arg(m_scan_k.get(), 2, m_scan_local * sizeof(cl_uint));
      size_t g = m_scan_local;
      Event e;
      RF_CL_CHECK(clEnqueueNDRangeKernel(q, m_scan_k.get(), 1, nullptr, &g, &g, 0, nullptr, e.out()));
      events.push_back({std::move(e), "morton sort"});
      set_args(m_scatter_k.get(), kin, vin, count, block_size, blocks, sh, hist, kout, vout);
      enqueue(q, m_scatter_k.get(), blocks, events);
      cur = 1 - cur;
    }
    return m_vals[cur].get();
  }

 private:
  static void enqueue(cl_command_queue q, cl_kernel k, size_t n, StageEvents& events) {
    Event e;
    RF_CL_CHECK(clEnqueueNDRangeKernel(q, k, 1, nullptr, &n, nullptr, 0, nullptr, e.out()));
    events.push_back({std::move(e), "morton sort"});
  }
  DeviceContext& m_ctx;
  uint32_t m_capacity;
  Kernel m_keys_k, m_count_k, m_scan_k, m_scatter_k;
  Mem m_keys[2], m_vals[2], m_hist;
  uint32_t m_max_blocks = 1;
  int m_key_bits = 2;
  size_t m_scan_local = 1;
  size_t m_bytes = 0;
};

}  // namespace

uint32_t choose_batch(const DeviceInfo& dev, int slots) {
  const uint64_t max_by_staging = kMaxStagingBytes / (sizeof(float4) * static_cast<uint64_t>(std::max(1, slots)));
  const uint64_t want = static_cast<uint64_t>(std::max<cl_uint>(1, dev.compute_units)) * (dev.is_gpu ? 4096 : 32768);
  return pow2_floor(std::clamp<uint64_t>(want, 16384, max_by_staging));
}

RenderStats render(DeviceContext& ctx, const CompiledScene& scene, const RfCamera& camera, const RenderSettings& s,
                   Film& film) {
  const bool do_camera = s.integrator == "pt" || s.integrator == "ibpt";
  const bool do_light = s.integrator == "lt" || s.integrator == "ibpt";
  if (!do_camera && !do_light)
    throw std::invalid_argument("--integrator " + s.integrator + ": unknown integrator (available: pt, lt, ibpt)");
  if (s.staging_buffers < 1 || s.staging_buffers > 8)
    throw std::invalid_argument("--staging-buffers must be between 1 and 8");
  if (s.max_depth < 1) throw std::invalid_argument("--max-depth must be at least 1");
  if (film.width() != camera.width || film.height() != camera.height)
    throw std::invalid_argument("film and camera sizes differ");
  RenderStats st;
  auto t0 = std::chrono::steady_clock::now();
  uint32_t batch = s.batch ? s.batch : choose_batch(ctx.info(), s.staging_buffers);
  if (static_cast<uint64_t>(batch) * sizeof(float4) * s.staging_buffers > kMaxStagingBytes)
    throw std::invalid_argument("--batch " + std::to_string(batch) + " with " + std::to_string(s.staging_buffers) +
                                " staging buffers exceeds the 16 MiB staging limit");
  if (s.samples > 0 && batch > s.samples) batch = static_cast<uint32_t>(s.samples);
  st.batch = batch;

  ProgramStats ps;
  Program prog = build_program(ctx, "rf_render.cl", "", &ps);
  st.kernel_build_seconds = ps.seconds;
  st.kernels_from_cache = ps.from_cache;

  DeviceScene dscene(ctx, scene);
  st.scene_bytes = dscene.bytes;

  Mem device_image;
  if (s.film == FilmMode::Device) {
    size_t bytes = static_cast<size_t>(film.width()) * film.height() * 4 * sizeof(float);
    if (bytes > ctx.info().max_alloc)
      throw std::invalid_argument("--film device: a " + std::to_string(film.width()) + "x" +
                                  std::to_string(film.height()) + " image needs " + std::to_string(bytes >> 20) +
                                  " MiB of device memory, more than the device allows in one buffer (" +
                                  std::to_string(ctx.info().max_alloc >> 20) + " MiB); use --film host");
    device_image = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "device film");
    const cl_float zero = 0.0f;
    RF_CL_CHECK(
        clEnqueueFillBuffer(ctx.compute(), device_image.get(), &zero, sizeof(zero), 0, bytes, 0, nullptr, nullptr));
    st.device_film_bytes = bytes;
  }

  RecordPipeline pipe(ctx, s.staging_buffers, batch, s.film, s.transfer, &film, device_image.get(), prog.get());
  st.transfer = pipe.transfer();
  st.staging_bytes = pipe.staging_bytes();
  std::unique_ptr<MortonSorter> sorter;
  if (do_camera && s.morton) {
    sorter = std::make_unique<MortonSorter>(ctx, prog.get(), batch, camera.width, camera.height);
    st.sampling_bytes = sorter->bytes();
  }
  Mem dummy_order = ctx.create_buffer(16, CL_MEM_READ_ONLY, nullptr, "order placeholder");
  Kernel trace = create_kernel(prog.get(), "pt_trace");
  Kernel lt_start = create_kernel(prog.get(), "lt_start_kernel");
  Kernel lt_bounce = create_kernel(prog.get(), "lt_bounce_kernel");
  Mem light_paths, alive;
  // The light pass's alive flags (rf_types.h, RF_ALIVE_SLOTS), read back one bounce behind.
  std::vector<cl_uint> alive_host(RF_ALIVE_SLOTS, 1u);
  std::vector<Event> alive_read(RF_ALIVE_SLOTS);
  if (do_light) {
    light_paths = ctx.create_buffer(static_cast<size_t>(batch) * sizeof(RfLightPath), CL_MEM_READ_WRITE, nullptr,
                                    "light path state");
    alive = ctx.create_buffer(RF_ALIVE_SLOTS * sizeof(cl_uint), CL_MEM_READ_WRITE, nullptr, "light path alive flags");
    st.sampling_bytes += static_cast<size_t>(batch) * sizeof(RfLightPath) + RF_ALIVE_SLOTS * sizeof(cl_uint);
  }

  RfBatchParams bp{};
  bp.seed = s.seed;
  bp.max_depth = s.max_depth;
  bp.rr_depth = s.rr_depth;
  bp.random_image = s.random_image ? 1 : 0;
  bp.sorted = s.morton ? 1 : 0;
  bp.num_lights = dscene.num_lights;
  bp.scene_epsilon = dscene.epsilon;
  bp.env_light = dscene.env_light;
  bp.mis = s.integrator == "ibpt" ? 1 : 0;
  bp.hide_emitters = s.hide_emitters ? 1 : 0;

  Progress progress(s.samples, s.integrator == "lt" ? "light paths" : "samples", s.quiet);
  auto t_loop = std::chrono::steady_clock::now();
  cl_mem nodes = dscene.nodes.get(), tris = dscene.tris.get(), normals = dscene.normals.get(),
         mats = dscene.materials.get(), lights = dscene.lights.get(), uvs = dscene.uvs.get(),
         texs = dscene.textures.get(), data = dscene.data.get();
  auto enqueue = [&](cl_kernel k, uint32_t n, StageEvents& events, const char* stage) {
    size_t global = n;
    Event e;
    RF_CL_CHECK(clEnqueueNDRangeKernel(ctx.compute(), k, 1, nullptr, &global, nullptr, 0, nullptr, e.out()));
    events.push_back({std::move(e), stage});
  };
  double flag_wait = 0;  // the host waiting for the light pass's alive flags
  auto wait_event = [](Event& e) {
    if (!e) return;
    cl_event h = e.get();
    RF_CL_CHECK(clWaitForEvents(1, &h));
    e.reset();
  };
  for (uint64_t done = 0; done < s.samples;) {
    const uint32_t n = static_cast<uint32_t>(std::min<uint64_t>(batch, s.samples - done));
    bp.index_base = s.first_index + done;
    bp.count = n;
    if (do_camera) {
      // Camera pass (figure 3 of the paper): sort, trace whole paths, one record each.
      RecordPipeline::Slot& slot = pipe.acquire();
      StageEvents events;
      cl_mem order = dummy_order.get();
      if (sorter) order = sorter->sort(bp.index_base, n, s.seed, bp.random_image, camera.width, camera.height, events);
      cl_mem rec = slot.dev.get();
      set_args(trace.get(), nodes, tris, normals, mats, lights, uvs, texs, data, camera, bp, order, rec);
      enqueue(trace.get(), n, events, bp.mis ? "ibpt camera paths" : "pt paths");
      pipe.submit(slot, n, std::move(events), Estimator::Camera, n);
    }
    if (do_light) {
      // Light pass (figure 4): one kernel per bounce, each bounce's records in their own
      // slot, so the records of bounce k are moved while bounce k+1 computes.
      // A batch's bounces end at max_depth, or once a bounce leaves no path alive: its flag
      // is read back while the next bounce computes, so at most one bounce runs idle (and an
      // unlimited depth costs only the bounces the paths use).
      cl_mem paths = light_paths.get(), flags = alive.get();
      constexpr int kFlagLag = 2;
      for (int b = 0; b < s.max_depth; ++b) {
        if (b >= kFlagLag) {
          auto tw = std::chrono::steady_clock::now();
          wait_event(alive_read[(b - kFlagLag) % RF_ALIVE_SLOTS]);
          flag_wait += seconds_since(tw);
          if (alive_host[(b - kFlagLag) % RF_ALIVE_SLOTS] == 0u) break;
        }
        const int slot_index = b % RF_ALIVE_SLOTS;
        const cl_uint zero = 0u;
        RF_CL_CHECK(clEnqueueFillBuffer(ctx.compute(), flags, &zero, sizeof(zero), slot_index * sizeof(cl_uint),
                                        sizeof(cl_uint), 0, nullptr, nullptr));
        RecordPipeline::Slot& slot = pipe.acquire();
        StageEvents events;
        cl_mem rec = slot.dev.get();
        cl_kernel k = b == 0 ? lt_start.get() : lt_bounce.get();
        bp.bounce = b;
        set_args(k, nodes, tris, normals, mats, lights, uvs, texs, data, camera, bp, paths, rec, flags);
        enqueue(k, n, events, b == 0 ? "light path start" : "light path bounces");
        RF_CL_CHECK(clEnqueueReadBuffer(ctx.compute(), flags, CL_FALSE, slot_index * sizeof(cl_uint), sizeof(cl_uint),
                                        &alive_host[slot_index], 0, nullptr, alive_read[slot_index].out()));
        pipe.submit(slot, n, std::move(events), Estimator::Light, b == 0 ? n : 0);
        st.light_bounces += 1;
      }
      // the flags of this batch's last bounces are read before the next batch reuses them
      for (Event& e : alive_read) wait_event(e);
    }
    done += n;
    st.batches += 1;
    progress.update(pipe.paths_completed() / (do_camera && do_light ? 2 : 1));
  }
  pipe.drain();
  RF_CL_CHECK(clFinish(ctx.compute()));
  if (s.film == FilmMode::Device) {
    std::vector<float> img(static_cast<size_t>(film.width()) * film.height() * 4);
    auto tc = std::chrono::steady_clock::now();
    RF_CL_CHECK(clEnqueueReadBuffer(ctx.compute(), device_image.get(), CL_TRUE, 0, img.size() * sizeof(float),
                                    img.data(), 0, nullptr, nullptr));
    film.add_image(img.data());
    st.pipeline.copy_seconds += seconds_since(tc);
  }
  if (s.film != FilmMode::Host) {
    film.add_paths(Estimator::Camera, pipe.paths_submitted(Estimator::Camera));
    film.add_paths(Estimator::Light, pipe.paths_submitted(Estimator::Light));
  }
  progress.update(pipe.paths_completed() / (do_camera && do_light ? 2 : 1));
  progress.finish();
  double copy_extra = st.pipeline.copy_seconds;
  st.pipeline = pipe.stats();
  st.pipeline.copy_seconds += copy_extra;
  st.pipeline.wait_seconds += flag_wait;
  st.samples = s.samples;
  st.host_film_bytes = film.bytes();
  st.seconds = seconds_since(t_loop);
  st.setup_seconds = seconds_since(t0) - st.seconds;
  return st;
}

}  // namespace rf
