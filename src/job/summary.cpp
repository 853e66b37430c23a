#include "job/summary.h"

#include <sys/resource.h>

namespace rf {

static double mib(size_t b) { return static_cast<double>(b) / (1024.0 * 1024.0); }

void print_summary(FILE* out, const DeviceDesc& device, const RenderSettings& s, const RenderStats& st, int width,
                   int height) {
  const PipelineStats& p = st.pipeline;
  const DeviceStats& d = st.device;
  const double sec = st.seconds > 0 ? st.seconds : 1e-9;
  std::fprintf(out, "rayfilm summary\n");
  const bool is_native = device.kind == "native";
  if (st.shares.size() > 1)
    std::fprintf(out, "  devices         %zu, one queue of sample indices (each device's share below)\n",
                 st.shares.size());
  else if (is_native)
    std::fprintf(out, "  device          %s, %u thread%s (%s)\n", device.name.c_str(), device.compute_units,
                 device.compute_units == 1 ? "" : "s", device.details.c_str());
  else
    std::fprintf(out, "  device          %s (%s)\n", device.name.c_str(), device.platform.c_str());
  const std::string depth = s.max_depth >= kUnlimitedDepth ? "unlimited" : std::to_string(s.max_depth);
  const ChainStats& c = st.chains;
  std::fprintf(out, "  integrator      %s, max depth %s, %dx%d, film %s, transfer %s", s.integrator->name(),
               depth.c_str(), width, height, film_mode_name(s.film),
               is_native ? "none" : transfer_mode_name(d.transfer));
  if (c.chains > 0)  // the chains choose their image positions: no Morton order, no image sampler
    std::fprintf(out, ", large steps %.2f\n", s.large_step);
  else
    std::fprintf(out, ", morton %s, image sampler %s\n", s.morton ? "on" : "off", s.random_image ? "random" : "sobol");
  if (c.chains > 0) {
    // Markov chains: what the bootstrap estimated, and how the chains moved.
    std::fprintf(out, "  chains          %u chains x %llu steps = %llu mutations, %u steps and %u records per pass\n",
                 c.chains, static_cast<unsigned long long>(c.steps), static_cast<unsigned long long>(c.mutations),
                 c.steps_per_pass, st.batch);
    std::fprintf(out,
                 "  normalization   b = %.6g (mean contribution of %llu bootstrap samples%s, standard error %.2f%%), "
                 "%.3f s\n",
                 c.b, static_cast<unsigned long long>(c.bootstrap), c.every_length ? " at every path length" : "",
                 c.b > 0 ? 100.0 * c.b_stderr / c.b : 0.0, c.bootstrap_seconds);
    if (c.b <= 0)
      std::fprintf(out, st.stopped && c.mutations == 0
                            ? "  chains          none started: stopped during the bootstrap\n"
                            : "  chains          none started: no bootstrap sample reached the camera (the image is "
                              "black)\n");
    const ChainCounters& k = c.counters;
    auto pct = [](uint64_t a, uint64_t n) { return n ? 100.0 * static_cast<double>(a) / static_cast<double>(n) : 0.0; };
    if (c.steps > 0)
      std::fprintf(out, "  acceptance      large steps %.1f%% of %llu, small steps %.1f%% of %llu\n",
                   pct(k.large_accepted, k.large_proposed), static_cast<unsigned long long>(k.large_proposed),
                   pct(k.small_accepted, k.small_proposed), static_cast<unsigned long long>(k.small_proposed));
  } else {
    std::fprintf(out, "  samples         %llu in %llu batches of %u", static_cast<unsigned long long>(st.samples),
                 static_cast<unsigned long long>(st.batches), st.batch);
    if (st.light_bounces > 0)
      std::fprintf(out, ", %llu light passes (%.1f per batch)", static_cast<unsigned long long>(st.light_bounces),
                   static_cast<double>(st.light_bounces) / static_cast<double>(st.batches > 0 ? st.batches : 1));
    std::fprintf(out, "\n");
  }
  if (is_native)
    std::fprintf(out, "  time            %.3f s render, %.3f s setup (ray queries built in %.3f s)\n", st.seconds,
                 st.setup_seconds, d.build_seconds);
  else
    std::fprintf(out, "  time            %.3f s render, %.3f s setup (kernels %s in %.3f s)\n", st.seconds,
                 st.setup_seconds, d.from_cache ? "from cache" : "built", d.build_seconds);
  std::fprintf(out, "  throughput      %.3f M %s/s, %.3f M records/s\n",
               static_cast<double>(st.samples - st.resumed) / sec * 1e-6, c.chains > 0 ? "mutations" : "samples",
               p.records / sec * 1e-6);
  std::fprintf(out,
               "  time split      device compute %.3f s, record copy %.3f s, host contribution %.3f s, waits %.3f s\n",
               d.device_seconds, d.copy_seconds, p.contribute_seconds, p.wait_seconds);
  // several devices: each one's share of the samples, its rate and its time split
  for (size_t i = 0; st.shares.size() > 1 && i < st.shares.size(); ++i) {
    const DeviceShare& sh = st.shares[i];
    std::fprintf(out,
                 "  device %-8zu %s: %llu samples (%.1f%%) in %llu batches, %.3f M/s; compute %.3f s, copy %.3f s, "
                 "contribution %.3f s, waits %.3f s\n",
                 i + 1, sh.name.c_str(), static_cast<unsigned long long>(sh.samples),
                 st.samples ? 100.0 * static_cast<double>(sh.samples) / static_cast<double>(st.samples) : 0.0,
                 static_cast<unsigned long long>(sh.batches),
                 sh.seconds > 0 ? static_cast<double>(sh.samples) / sh.seconds * 1e-6 : 0.0, sh.device_seconds,
                 sh.copy_seconds, sh.contribute_seconds, sh.wait_seconds);
  }
  if (!d.stage_seconds.empty()) {
    std::fprintf(out, is_native ? "  passes         " : "  kernels        ");
    for (size_t i = 0; i < d.stage_seconds.size(); ++i)
      std::fprintf(out, "%s %s %.3f s", i ? "," : "", d.stage_seconds[i].first.c_str(), d.stage_seconds[i].second);
    std::fprintf(out, "\n");
  }
  std::fprintf(out,
               "  records         %llu slots: %llu added, %llu empty, %llu zero, %llu rejected (%llu outside, %llu "
               "non-finite)\n",
               static_cast<unsigned long long>(p.records), static_cast<unsigned long long>(p.film.added),
               static_cast<unsigned long long>(p.film.empty), static_cast<unsigned long long>(p.film.zero),
               static_cast<unsigned long long>(p.film.rejected_coords + p.film.rejected_nonfinite),
               static_cast<unsigned long long>(p.film.rejected_coords),
               static_cast<unsigned long long>(p.film.rejected_nonfinite));
  std::fprintf(out, "  device memory   staging %.2f MiB, %s %.2f MiB, scene %.2f MiB", mib(d.staging_bytes),
               c.chains > 0 ? "chain state" : "sampling", mib(d.sampling_bytes), mib(d.scene_bytes));
  if (d.device_film_bytes) std::fprintf(out, ", device film %.2f MiB", mib(d.device_film_bytes));
  struct rusage ru;
  const double peak = getrusage(RUSAGE_SELF, &ru) == 0 ? static_cast<double>(ru.ru_maxrss) / 1024.0 : 0.0;  // KiB
  std::fprintf(out, "\n  host memory     film %.2f MiB, peak resident %.0f MiB\n", mib(st.host_film_bytes), peak);
  if (!st.film_storage.empty()) std::fprintf(out, "  film            %s\n", st.film_storage.c_str());
  if (s.film == FilmMode::Host) {
    // The host keeps up when it adds a chunk's records faster than the device makes the next.
    // A film that took longer than all the device's compute, and a sizable share of the render,
    // is what the render waited for (docs/film.md, "Keeping up").
    const double share = p.contribute_seconds / sec;
    std::fprintf(out, "  host film       contribution %.3f s against device %.3f s (%.0f%% of the render)\n",
                 p.contribute_seconds, d.device_seconds, 100.0 * share);
    if (p.contribute_seconds > d.device_seconds && share > 0.25)
      std::fprintf(
          out, "  host film       the host could not keep up: adding the records took longer than computing them\n");
  }
  std::fflush(out);
}

}  // namespace rf
