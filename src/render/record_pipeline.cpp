#include "render/record_pipeline.h"

#include <algorithm>

#include "device/program.h"

namespace rf {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* film_mode_name(FilmMode m) {
  switch (m) {
    case FilmMode::Host:
      return "host";
    case FilmMode::Device:
      return "device";
    case FilmMode::Discard:
      return "discard";
  }
  return "?";
}
const char* transfer_mode_name(TransferMode m) {
  switch (m) {
    case TransferMode::Auto:
      return "auto";
    case TransferMode::Copy:
      return "copy";
    case TransferMode::Map:
      return "map";
  }
  return "?";
}

RecordPipeline::RecordPipeline(DeviceContext& ctx, int num_slots, size_t capacity, FilmMode film, TransferMode transfer,
                               Film* host_film, cl_mem device_image, cl_program film_program)
    : m_ctx(ctx),
      m_slots(static_cast<size_t>(num_slots)),
      m_capacity(capacity),
      m_film_mode(film),
      m_transfer(transfer),
      m_film(host_film),
      m_device_image(device_image) {
  if (m_transfer == TransferMode::Auto)
    m_transfer = ctx.info().host_unified_memory ? TransferMode::Map : TransferMode::Copy;
  const size_t bytes = capacity * sizeof(float4);
  for (Slot& s : m_slots) {
    if (film == FilmMode::Host && m_transfer == TransferMode::Map) {
      s.dev = ctx.create_buffer(bytes, CL_MEM_WRITE_ONLY | CL_MEM_ALLOC_HOST_PTR, nullptr, "staging (mapped)");
    } else {
      s.dev = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "staging");
      if (film == FilmMode::Host) {
        s.pinned =
            ctx.create_buffer(bytes, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, nullptr, "staging (pinned host)");
        cl_int err = CL_SUCCESS;
        s.host = static_cast<float4*>(clEnqueueMapBuffer(
            ctx.transfer(), s.pinned.get(), CL_TRUE, CL_MAP_WRITE | CL_MAP_READ, 0, bytes, 0, nullptr, nullptr, &err));
        RF_CL_CHECK_ERR(err, "clEnqueueMapBuffer(pinned staging)");
      }
    }
    m_staging_bytes += bytes;
  }
  if (film == FilmMode::Device) {
    m_add_kernel = create_kernel(film_program, "film_device_add");
    const cl_uint zero = 0;
    m_rejected = ctx.create_buffer(sizeof(cl_uint), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, &zero, "rejected count");
  }
}

RecordPipeline::~RecordPipeline() {
  // Leave no command in flight that references our buffers.
  clFinish(m_ctx.compute());
  clFinish(m_ctx.transfer());
  for (Slot& s : m_slots)
    if (s.host) clEnqueueUnmapMemObject(m_ctx.transfer(), s.pinned.get(), s.host, 0, nullptr, nullptr);
  clFinish(m_ctx.transfer());
}

RecordPipeline::Slot& RecordPipeline::acquire() {
  Slot* s = &m_slots[m_next];
  if (s->busy) {
    // Chunks complete in submission order, so the oldest pending chunk owns this slot.
    while (s->busy) complete_oldest();
  }
  m_next = (m_next + 1) % m_slots.size();
  return *s;
}

void RecordPipeline::submit(Slot& slot, uint32_t count, StageEvents kernels, Estimator est, uint64_t paths) {
  Pending p;
  p.slot = &slot;
  p.count = count;
  p.kernels = std::move(kernels);
  p.est = est;
  p.paths = paths;
  m_paths[static_cast<int>(est)] += paths;
  cl_event done = p.kernels.empty() ? nullptr : p.kernels.back().event.get();
  const size_t bytes = static_cast<size_t>(count) * sizeof(float4);
  switch (m_film_mode) {
    case FilmMode::Host:
      if (count > 0 && m_transfer == TransferMode::Copy) {
        RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.transfer(), slot.dev.get(), CL_FALSE, 0, bytes, slot.host, done ? 1 : 0,
                                        done ? &done : nullptr, p.ready.out()));
        RF_CL_CHECK(clFlush(m_ctx.transfer()));
      } else if (count > 0) {
        cl_int err = CL_SUCCESS;
        p.mapped = static_cast<float4*>(clEnqueueMapBuffer(m_ctx.compute(), slot.dev.get(), CL_FALSE, CL_MAP_READ, 0,
                                                           bytes, 0, nullptr, p.ready.out(), &err));
        RF_CL_CHECK_ERR(err, "clEnqueueMapBuffer(staging)");
      }
      break;
    case FilmMode::Device:
      if (count > 0) {
        int w = m_film->width(), h = m_film->height();
        cl_mem rec = slot.dev.get(), rej = m_rejected.get();
        set_args(m_add_kernel.get(), rec, count, w, h, m_device_image, rej);
        size_t global = count;
        Event e;
        RF_CL_CHECK(clEnqueueNDRangeKernel(m_ctx.compute(), m_add_kernel.get(), 1, nullptr, &global, nullptr, 0,
                                           nullptr, e.out()));
        p.kernels.push_back({std::move(e), "device film add"});
      }
      break;
    case FilmMode::Discard:
      break;
  }
  RF_CL_CHECK(clFlush(m_ctx.compute()));
  slot.busy = true;
  m_pending.push_back(std::move(p));
}

void RecordPipeline::complete_oldest() {
  Pending p = std::move(m_pending.front());
  m_pending.pop_front();
  auto t0 = std::chrono::steady_clock::now();
  cl_event wait = p.ready ? p.ready.get() : (p.kernels.empty() ? nullptr : p.kernels.back().event.get());
  if (wait) RF_CL_CHECK(clWaitForEvents(1, &wait));
  m_stats.wait_seconds += seconds_since(t0);
  for (const StageEvent& e : p.kernels) {
    double t = event_seconds(e.event.get());
    m_stats.device_seconds += t;
    auto it = std::find_if(m_stats.stage_seconds.begin(), m_stats.stage_seconds.end(),
                           [&](const auto& kv) { return kv.first == e.stage; });
    if (it == m_stats.stage_seconds.end())
      m_stats.stage_seconds.emplace_back(e.stage, t);
    else
      it->second += t;
  }
  if (p.ready) m_stats.copy_seconds += event_seconds(p.ready.get());
  if (m_film_mode == FilmMode::Host && p.count > 0) {
    const float4* recs = m_transfer == TransferMode::Copy ? p.slot->host : p.mapped;
    auto t1 = std::chrono::steady_clock::now();
    m_stats.film.merge(m_film->contribute(recs, p.count));
    m_stats.contribute_seconds += seconds_since(t1);
    if (p.mapped)
      RF_CL_CHECK(clEnqueueUnmapMemObject(m_ctx.compute(), p.slot->dev.get(), p.mapped, 0, nullptr, nullptr));
  }
  if (m_film_mode == FilmMode::Host) m_film->add_paths(p.est, p.paths);
  m_stats.records += p.count;
  m_paths_done += p.paths;
  m_stats.chunks += 1;
  p.slot->busy = false;
}

void RecordPipeline::drain() {
  while (!m_pending.empty()) complete_oldest();
  if (m_film_mode == FilmMode::Device) {
    cl_uint rejected = 0;
    RF_CL_CHECK(clEnqueueReadBuffer(m_ctx.compute(), m_rejected.get(), CL_TRUE, 0, sizeof(rejected), &rejected, 0,
                                    nullptr, nullptr));
    m_stats.film.rejected_coords = rejected;  // the device kernel does not tell the two apart
  }
}

}  // namespace rf
