// main.cpp: the rayfilm command: `render`, `devices`.
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/bench_film.h"
#include "app/merge.h"
#include "device/backend.h"
#include "device/native_backend.h"
#include "film/film_file.h"
#include "film/image_tools.h"
#include "film/output.h"
#include "film/placement.h"
#include "job/render_job.h"
#include "job/summary.h"
#include "mpi/world.h"
#include "render/checkpoint.h"
#include "render/integrator.h"
#include "render/markov.h"
#include "render/multi_device.h"
#include "render/render.h"
#include "render/render_options.h"
#include "scene/builtin.h"
#include "scene/mitsuba_xml.h"
#include "scene/scene_file.h"
#include "util/cpus.h"
#include "util/index_range.h"
#include "util/paths.h"
#include "util/threads.h"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitDevice = 4;

// A render under MPI: every rank passed its checks and agreed to start (World::agree_to_start).
bool g_render_started = false;
// The render subcommand is the one run (an error before its start is agreed on by all ranks).
bool g_rendering = false;

// Under MPI, an error before the render starts is agreed on by every rank, and said once: by
// rank 0 where it failed too (the same scene, the same options), else by the ranks that did.
// After the start, a rank's error stops every rank (World::abort). Ranks other than 0 say who
// they are.
[[noreturn]] void fail(int code, const std::string& msg) {
  rf::World& w = rf::World::get();
  auto say = [&] {
    std::fprintf(stderr, "rayfilm: error: %s%s\n", w.rank() > 0 ? (w.who() + ": ").c_str() : "", msg.c_str());
  };
  if (w.distributed() && g_rendering && !g_render_started) {
    const bool root_failed = w.agree_to_start(true).root_failed;
    if (w.rank() == 0 || !root_failed) say();
    std::fflush(stderr);
    w.finalize();
    std::exit(code);
  }
  say();
  w.abort(code);
}

// Numbers as people write them, checked before CLI11 converts them: CLI11 alone reads 0x4 as 4,
// 0b11 as 3, and wraps -1 into an unsigned option's largest value (a render of 1.8e19 samples).
CLI::Validator whole_number(long long min, unsigned long long max) {
  const std::string range = "a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& v) -> std::string {
        const bool minus = !v.empty() && v[0] == '-';
        if (v.size() == (minus ? 1u : 0u) || v.find_first_not_of("0123456789", minus ? 1 : 0) != std::string::npos)
          return "expected " + range + ", not '" + v + "'";
        errno = 0;
        if (minus) {
          const long long x = std::strtoll(v.c_str(), nullptr, 10);
          if (errno == ERANGE || x < min) return "expected " + range + ", not " + v;
        } else {
          const unsigned long long x = std::strtoull(v.c_str(), nullptr, 10);
          if (errno == ERANGE || x > max) return "expected " + range + ", not " + v;
        }
        return "";
      },
      "", "whole number");
}

// A finite decimal number (--exposure nan would write a black image).
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x) ||
            v.find_first_of("xXpP") != std::string::npos)
          return "expected a finite decimal number, not '" + v + "'";
        return "";
      },
      "", "finite number");
}

// A finite number above `lo` (or at least `lo`): a threshold or a scale that cannot be negative.
CLI::Validator number_above(double lo, bool or_equal) {
  const std::string want = std::string(or_equal ? "at least " : "more than ") + (lo == 0 ? "0" : std::to_string(lo));
  return CLI::Validator(
      [lo, or_equal, want](std::string& v) -> std::string {
        const std::string finite = finite_number()(v);
        if (!finite.empty()) return finite;
        const double x = std::strtod(v.c_str(), nullptr);
        if (or_equal ? !(x >= lo) : !(x > lo)) return "expected a number " + want + ", not " + v;
        return "";
      },
      "", "number");
}

// An exposure in stops: 2^E scales the image, so beyond +-64 every pixel of a PNG is white or
// black (rf::kMaxExposureStops).
CLI::Validator exposure_stops() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        const std::string finite = finite_number()(v);
        if (!finite.empty()) return finite;
        if (std::fabs(std::strtod(v.c_str(), nullptr)) > rf::kMaxExposureStops)
          return "an exposure of " + v + " stops makes every pixel white or black (at most " +
                 std::to_string(static_cast<int>(rf::kMaxExposureStops)) + " either way)";
        return "";
      },
      "", "stops");
}

// --time: "90", "90s", "2.5m", "1h", "1d" (a number of seconds, minutes, hours, days).
double parse_duration(const std::string& v, const std::string& flag) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  const std::string unit = end ? end : "";
  static const std::map<std::string, double> units = {{"", 1}, {"s", 1}, {"m", 60}, {"h", 3600}, {"d", 86400}};
  if (v.empty() || end == v.c_str() || errno == ERANGE || !std::isfinite(x) || !units.count(unit) ||
      v.find_first_of("xXpP") != std::string::npos)
    throw std::invalid_argument(flag + " " + v + ": expected a duration such as 90, 90s, 2.5m, 1h or 1d");
  if (!(x > 0)) throw std::invalid_argument(flag + " " + v + ": the duration must be more than 0");
  return x * units.at(unit);
}

// Interrupts. The first SIGINT or SIGTERM stops the render at the next batch boundary; the
// batches in flight finish, the image of what was done is written (its metadata counts its
// samples) and rayfilm exits with 128 + the signal. A second one exits at once, removing the
// partial image file if one is being written.
//
// Under a launcher, a rank may get the terminal's SIGINT and then the launcher's SIGTERM for the
// same Ctrl-C (srun): there a second signal aborts only when it is of the same kind, and rank 0
// alone says it was interrupted (set in catch_interrupts, before any signal).
std::atomic<int> g_signal{0};
bool g_same_kind_aborts = false;  // launched by MPI
char g_interrupted[512] =
    "\nrayfilm: interrupted: finishing the batches in flight and writing the image of what was done "
    "(interrupt again to abort)\n";

extern "C" void on_interrupt(int sig) {
  int none = 0;
  if (!g_signal.compare_exchange_strong(none, sig)) {
    if (g_same_kind_aborts && g_signal.load() != sig) return;  // mpirun's SIGTERM after the terminal's SIGINT
    if (const char* p = rf::partial_image_in_progress()) unlink(p);
    if (const char* p = rf::partial_checkpoint_in_progress()) unlink(p);
    _exit(128 + sig);
  }
  ssize_t ignored = write(STDERR_FILENO, g_interrupted, std::strlen(g_interrupted));
  (void)ignored;
}

// Until a render starts, and in the commands that do not render (merge, convert, diff), an
// interrupt ends the process at once, removing the partial file it may be writing.
extern "C" void on_abort(int sig) {
  if (const char* p = rf::partial_image_in_progress()) unlink(p);
  if (const char* p = rf::partial_checkpoint_in_progress()) unlink(p);
  _exit(128 + sig);
}

void catch_aborts() {
  struct sigaction sa {};
  sa.sa_handler = on_abort;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

void catch_interrupts() {
  const rf::World& w = rf::World::get();
  if (w.launched()) {
    g_same_kind_aborts = true;
    if (w.rank() > 0) g_interrupted[0] = '\0';  // rank 0 speaks for all
    // mpirun's own SIGTERM (Ctrl-C) comes with its SIGKILL a moment later: no promise then
    if (w.rank() == 0 && std::getenv("OMPI_COMM_WORLD_SIZE"))
      std::snprintf(
          g_interrupted, sizeof g_interrupted,
          "\nrayfilm: interrupted: finishing the batches in flight and writing the image of what was done, "
          "if mpirun leaves the time (after its own SIGTERM it kills the ranks %s s later)\n",
          std::getenv("OMPI_MCA_odls_base_sigkill_timeout") ? std::getenv("OMPI_MCA_odls_base_sigkill_timeout") : "1");
  }
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// "pt (path tracing), lt (light tracing), ...": every registered integrator.
std::string integrator_help() {
  std::string out;
  for (const rf::Integrator* i : rf::all_integrators())
    out += std::string(out.empty() ? "" : ", ") + i->name() + " (" + i->description() + ")";
  return out;
}

struct Resolution {
  int w = 0, h = 0;
};

Resolution parse_resolution(const std::string& s) {
  size_t x = s.find_first_of("xX");
  auto bad = [&](const std::string& why) -> Resolution { throw std::invalid_argument("--res " + s + ": " + why); };
  if (x == std::string::npos || x == 0 || x + 1 >= s.size()) return bad("expected WxH, e.g. 512x512");
  auto num = [&](const std::string& t) -> long {
    if (t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) bad("expected WxH with whole numbers");
    return std::stol(t);
  };
  long w = num(s.substr(0, x)), h = num(s.substr(x + 1));
  if (w < 1 || h < 1 || w > RF_MAX_IMAGE_DIM || h > RF_MAX_IMAGE_DIM)
    bad("width and height must be between 1 and 65535 (the record format's 16-bit coordinates)");
  return Resolution{static_cast<int>(w), static_cast<int>(h)};
}

int cmd_devices() {
  auto devices = rf::list_all_devices();
  auto def = rf::select_device_desc(devices, "");
  for (const auto& d : devices) {
    std::printf("[%d]%s %s%s\n     platform: %s\n     type %s, %u %s, %.1f GiB memory", d.index,
                d.index == def.index ? " (default)" : "", d.kind == "native" ? "(--device cpu) " : "", d.name.c_str(),
                d.platform.c_str(), d.type.c_str(), d.compute_units, d.kind == "native" ? "threads" : "compute units",
                d.global_mem / 1073741824.0);
    if (d.kind != "native") std::printf(", max buffer %.1f GiB", d.max_alloc / 1073741824.0);
    std::printf(", %s\n", d.details.c_str());
  }
  return 0;
}

struct RenderArgs {
  std::string scene_file;
  std::vector<std::string> defines;
  std::string scene_name;
  std::string integrator = "pt";
  uint64_t spp = 0, samples = 0;
  std::string res;
  int max_depth = 6;
  int rr_depth = -1;
  std::string device;
  int threads = 0;
  std::string output;
  std::string png;
  bool no_output = false;
  uint32_t seed = 0;
  std::string film = "host";
  std::string transfer = "auto";
  std::string image_sampler = "sobol";
  bool no_morton = false;
  bool no_huge_pages = false;
  int film_threads = 0;
  std::string film_memory;
  std::string film_dir;
  std::string exr_compression = "zip";
  bool exr_half = false;
  int staging = 3;
  uint32_t batch = 0;
  float exposure = 0.0f;
  bool quiet = false;
  bool hide_emitters = false;
  std::string filter;
  float large_step = 0.3f;
  uint64_t bootstrap = 0;
  uint32_t chains = 0;
  std::string time;
  std::string checkpoint, checkpoint_every, resume;
  std::string part;
  std::string mpi_schedule = "dynamic";
};

// The render's arguments as its checkpoint keeps them (`render --resume FILE` alone goes on
// from them): every option given, with paths made absolute, and the output named.
std::vector<std::string> resume_args(const CLI::App& sub, const std::string& output) {
  static const char* const paths[] = {"SCENE_FILE", "--png", "--film-dir", "--checkpoint"};
  std::vector<std::string> args;
  for (const CLI::Option* o : sub.get_options()) {
    if (o->count() == 0) continue;
    const bool positional = o->get_lnames().empty() && o->get_snames().empty();
    const std::string name = positional                 ? o->get_name()
                             : !o->get_lnames().empty() ? "--" + o->get_lnames()[0]
                                                        : "-" + o->get_snames()[0];
    if (name == "--resume" || name == "--output" || name == "--help") continue;
    if (o->get_expected_max() == 0) {  // a flag
      args.push_back(name);
      continue;
    }
    const bool path = std::find(std::begin(paths), std::end(paths), name) != std::end(paths);
    for (const std::string& v : o->results()) {
      if (!positional) args.push_back(name);
      args.push_back(path ? std::filesystem::absolute(v).string() : v);
    }
  }
  if (!output.empty()) args.insert(args.end(), {"--output", std::filesystem::absolute(output).string()});
  return args;
}

int cmd_render(RenderArgs a, const CLI::App& sub) {
  // A resumed render checkpoints to the file it was resumed from, unless --checkpoint names
  // another: a copy of a checkpoint goes on in the copy, never over the newer original.
  if (!a.resume.empty()) rf::read_checkpoint(a.resume);  // a file that is no checkpoint is said as such first
  if (!a.resume.empty() && a.checkpoint.empty()) a.checkpoint = a.resume;
  // ---- the arguments, mapped to a render job (job/render_job.h), which checks the rest
  // An empty value is never meant as the default (--res "" from an unset shell variable).
  for (const CLI::Option* o : sub.get_options())
    if (o->count() > 0 && o->get_type_size() != 0)
      for (const std::string& v : o->results())
        if (v.empty()) throw std::invalid_argument(o->get_name() + ": empty value");
  if (!a.scene_file.empty() && !a.scene_name.empty())
    throw std::invalid_argument("give either a SCENE_FILE or --scene, not both");
  std::map<std::string, std::string> defines;
  for (const std::string& d : a.defines) {
    size_t eq = d.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("-D " + d + ": expected name=value");
    defines[d.substr(0, eq)] = d.substr(eq + 1);
  }
  rf::Scene scene;
  if (!a.scene_file.empty()) {
    scene = rf::load_scene_file(a.scene_file, defines);
  } else {
    if (!defines.empty()) throw std::invalid_argument("-D applies to scene files only");
    scene = rf::builtin_scene(a.scene_name.empty() ? "cornell-teapot" : a.scene_name);
  }
  rf::JobRequest req;
  rf::RenderOptions& o = req.options;
  if (sub.count("--integrator")) o.integrator = a.integrator;
  if (sub.count("--spp")) o.spp = a.spp;
  if (sub.count("--samples")) o.samples = a.samples;
  if (!a.res.empty()) {
    const Resolution r = parse_resolution(a.res);
    o.width = r.w, o.height = r.h;
  }
  if (sub.count("--max-depth")) o.max_depth = a.max_depth;
  if (sub.count("--rr-depth")) o.rr_depth = a.rr_depth;
  if (sub.count("--seed")) o.seed = a.seed;
  o.film = a.film;
  if (sub.count("--transfer")) o.transfer = a.transfer;
  if (sub.count("--image-sampler")) o.image_sampler = a.image_sampler;
  o.no_morton = a.no_morton;
  o.hide_emitters = a.hide_emitters;
  o.staging = a.staging;
  if (sub.count("--batch")) o.batch = a.batch;
  if (sub.count("--large-step")) o.large_step = a.large_step;
  if (sub.count("--bootstrap-samples")) o.bootstrap = a.bootstrap;
  if (sub.count("--chains")) o.chains = a.chains;
  o.filter = a.filter;
  if (!a.time.empty()) o.time_budget = parse_duration(a.time, "--time");
  o.device = a.device;
  if (sub.count("--threads")) o.threads = a.threads;
  req.part = a.part;

  // The outputs: checked here for what only the command knows (formats, flags that go together).
  std::string output = a.output;
  if (a.film == "discard" && (!a.output.empty() || !a.png.empty()))
    throw std::invalid_argument("--film discard keeps no image; drop -o/--png (or use --no-output)");
  if (a.no_output && (!a.output.empty() || !a.png.empty()))
    throw std::invalid_argument("--no-output contradicts -o/--png");
  bool write = !a.no_output && a.film != "discard";
  if (write && output.empty()) output = scene.name + ".exr";
  if (write) rf::check_output_path(output, "-o");
  rf::exr_compression_from_name(a.exr_compression);  // throws on an unknown name
  if ((sub.count("--exr-compression") || a.exr_half) &&
      (!write || rf::image_format_for(output, "-o") != rf::ImageFormat::Exr))
    throw std::invalid_argument(std::string(a.exr_half ? "--exr-half" : "--exr-compression") +
                                " applies to an EXR output (-o NAME.exr)");
  if (sub.count("--film-threads") && (a.film_threads < 1 || a.film_threads > rf::kMaxThreads))
    throw std::invalid_argument("--film-threads must be between 1 and " + std::to_string(rf::kMaxThreads));
  if (write && !a.png.empty()) {
    if (rf::image_format_for(a.png, "--png") != rf::ImageFormat::Png)
      throw std::invalid_argument("--png " + a.png + ": the file name must end in .png");
    rf::check_output_path(a.png, "--png");
  }
  // Under MPI every rank renders, rank 0 alone writes (the others keep an out-of-core film in $TMPDIR).
  rf::World& world = rf::World::get();
  const bool root = world.rank() == 0;
  if (!root) write = false;
  if (a.mpi_schedule != "dynamic" && a.mpi_schedule != "static")
    throw std::invalid_argument("--mpi-schedule " + a.mpi_schedule + ": expected dynamic or static");
  req.world = &world;
  req.mpi_schedule = a.mpi_schedule == "static" ? rf::Schedule::Static : rf::Schedule::Dynamic;
  if (write) {
    req.image = output;
    req.outputs.push_back({output, "-o"});
    if (!a.png.empty()) req.outputs.push_back({a.png, "--png"});
  }
  req.film_dir = a.film_dir;
  req.film_memory = a.film_memory.empty() ? 0 : rf::parse_size(a.film_memory, "--film-memory");
  req.huge_pages = !a.no_huge_pages;
  req.film_threads = a.film_threads;
  req.checkpoint = a.checkpoint;
  if (!a.checkpoint_every.empty() && a.checkpoint.empty())
    throw std::invalid_argument("--checkpoint-every needs --checkpoint FILE");
  req.checkpoint_every =
      a.checkpoint_every.empty() ? 600.0 : parse_duration(a.checkpoint_every, "--checkpoint-every");
  req.resume = a.resume;
  if (!a.checkpoint.empty()) req.resume_args = resume_args(sub, write ? output : "");

  const std::unique_ptr<rf::RenderJob> job = rf::RenderJob::plan(scene, req);
  const rf::RenderSettings& s = job->settings();
  const Resolution r{job->width(), job->height()};
  const uint64_t samples = job->total_samples();
  rf::Film& film = job->film();
  const bool resuming = job->resumed() != nullptr;
  const bool checkpoints = job->checkpoints();
  // What the image depends on, in a mergeable EXR's header (rayfilm merge compares it).
  const bool mergeable = write && !s.integrator->chains() && rf::image_format_for(output, "-o") == rf::ImageFormat::Exr;
  if (resuming && !a.quiet)
    std::fprintf(stderr, "rayfilm: resuming from %s: %llu of %llu samples done\n", a.resume.c_str(),
                 static_cast<unsigned long long>(job->resumed()->state.done),
                 static_cast<unsigned long long>(s.samples));
  // A launcher binds ranks to cores (Open MPI: one core each for up to 2 ranks): the native
  // device then runs on what the binding leaves it, which the user should know.
  if (world.launched() && job->devices().natives() > 0 && a.threads == 0 && world.rank() == 0 &&
      rf::usable_cpus() < static_cast<int>(std::thread::hardware_concurrency()))
    std::fprintf(stderr,
                 "rayfilm: warning: the launcher bound this rank to %d of the machine's %u CPUs; the native device "
                 "uses those (mpirun --bind-to none, or --map-by ppr:1:node:PE=N, gives a rank more)\n",
                 rf::usable_cpus(), std::thread::hardware_concurrency());
  rf::JobCallbacks cb;
  cb.quiet = a.quiet;
  cb.stop = [] { return g_signal.load() != 0; };
  cb.warn = [](const std::string& w) { std::fprintf(stderr, "\nrayfilm: warning: %s\n", w.c_str()); };
  bool usage_failure = false;
  cb.start = [&] {
    if (root)  // every rank loads the same scene: rank 0 says what it has to say of it
      for (const std::string& w : scene.warnings) std::fprintf(stderr, "rayfilm: warning: %s\n", w.c_str());
    if (!a.quiet && root)
      std::fprintf(stderr, "rayfilm: rendering %s (%zu triangles, %zu emitters) at %dx%d, %llu samples on %s\n",
                   scene.name.c_str(), job->compiled().tris.size(), job->compiled().lights.size(), r.w, r.h,
                   static_cast<unsigned long long>(s.samples), job->device_names().c_str());
    // Open MPI's mpirun answers Ctrl-C by killing every rank odls_base_sigkill_timeout seconds
    // after a SIGTERM (1 by default): too soon for a large image. Rank 0 says how to stop it so
    // that its image is written: its own interrupt ends every rank at its next batch.
    if (world.distributed() && root && !a.quiet && std::getenv("OMPI_COMM_WORLD_SIZE")) {
      const char* grace = std::getenv("OMPI_MCA_odls_base_sigkill_timeout");
      std::fprintf(stderr,
                   "rayfilm: to stop this render and keep its image, kill -INT %d (rank 0, on %s); mpirun kills the "
                   "ranks %s s after Ctrl-C, which may be too soon to write it (--mca odls_base_sigkill_timeout N)\n",
                   static_cast<int>(getpid()), world.host().c_str(), grace && *grace ? grace : "1");
    }
    catch_interrupts();
    // MPI: every rank checked what it could; all start, or none (fail() says why, once)
    if (world.distributed() && world.agree_to_start(false).any_failed) {
      usage_failure = true;
      return false;
    }
    g_render_started = true;
    return true;
  };
  rf::RenderStats st = job->run(cb);
  if (usage_failure) return kExitUsage;
  if (world.distributed() && !root) return g_signal.load() ? 128 + g_signal.load() : 0;
  const std::string device_names = job->device_names();
  const rf::ReduceStats& reduced = job->reduced();
  const std::vector<rf::RankShare>& ranks = job->ranks();
  const std::string& checkpoint_error = job->checkpoint_error();
  const int sig = g_signal.load();
  const char* why = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "the time budget";
  if (st.stopped && st.samples == 0) {
    if (write) std::fprintf(stderr, "rayfilm: stopped by %s before any sample was done: no image written\n", why);
    if (sig) return 128 + sig;
  }
  if (st.stopped && !a.quiet)
    std::fprintf(stderr, "rayfilm: stopped by %s after %llu of %llu samples; the image holds those\n", why,
                 static_cast<unsigned long long>(st.samples), static_cast<unsigned long long>(s.samples));
  write = write && st.samples > 0;
  // Records that could not be added (not finite, outside the image) never reach the film; a
  // render that lost all of them has no image to give.
  const std::string dropped = rf::dropped_records_warning(st, s.film);
  if (!dropped.empty()) std::fprintf(stderr, "rayfilm: warning: %s\n", dropped.c_str());

  if (write) {
    rf::OutputOptions opt;
    opt.exposure = a.exposure;
    opt.exr_compression = a.exr_compression;
    opt.exr_half = a.exr_half;
    opt.progress = !a.quiet;
    opt.metadata["rayfilm:integrator"] = s.integrator->name();
    opt.metadata["rayfilm:samples"] = std::to_string(st.samples);
    opt.metadata["rayfilm:spp"] = std::to_string(static_cast<double>(st.samples) / (static_cast<double>(r.w) * r.h));
    if (st.stopped)
      opt.metadata["rayfilm:stopped"] = std::string("by ") + why + " after " + std::to_string(st.samples) + " of " +
                                        std::to_string(s.samples) + " samples";
    if (resuming)
      opt.metadata["rayfilm:resumed"] = "from " + a.resume + " holding " + std::to_string(st.resumed) + " samples";
    opt.metadata["rayfilm:max_depth"] = std::to_string(s.max_depth);
    opt.metadata["rayfilm:seconds"] = std::to_string(st.seconds);
    opt.metadata["rayfilm:device"] =
        world.distributed() ? std::to_string(world.size()) + " MPI ranks; rank 0: " + device_names : device_names;
    opt.metadata["rayfilm:scene"] = scene.name;
    if (!a.part.empty())
      opt.metadata["rayfilm:part"] = std::to_string(job->part_k()) + "/" + std::to_string(job->part_n()) + " of " +
                                     std::to_string(samples) + " samples";
    if (mergeable) {
      rf::FilmProvenance prov;
      prov.identity = job->identity();
      prov.paths[0] = film.paths(rf::Estimator::Camera);
      prov.paths[1] = film.paths(rf::Estimator::Light);
      prov.ranges = {{s.first_index, s.first_index + st.samples}};
      // a stopped MPI render holds pieces from everywhere in its range: not one to merge
      if (!world.distributed() || !st.stopped) rf::put_provenance(prov, opt.metadata);
    }
    rf::write_image(film, output, opt);
    if (!a.png.empty()) rf::write_image(film, a.png, opt);
  }
  rf::print_summary(stdout, job->devices().backends.front()->desc(), s, st, r.w, r.h);
  if (world.distributed()) {
    std::printf("  mpi             %d ranks, %s schedule; films reduced to rank 0 in %d bands (%.1f MiB from each rank) in "
                "%.3f s, after %.3f s waiting for the last rank\n",
                world.size(), a.mpi_schedule.c_str(), reduced.bands, static_cast<double>(reduced.bytes) / 1048576.0,
                reduced.seconds, reduced.wait_seconds);
    for (size_t k = 0; k < ranks.size(); ++k) {
      const rf::RankShare& x = ranks[k];
      std::printf("  rank %-10zu %s, %d device%s: %llu samples (%.1f%%), %.3f M/s; compute %.3f s, copy %.3f s, "
                  "contribution %.3f s, waits %.3f s\n",
                  k, x.host.c_str(), x.devices, x.devices == 1 ? "" : "s", static_cast<unsigned long long>(x.samples),
                  st.samples ? 100.0 * static_cast<double>(x.samples) / static_cast<double>(st.samples) : 0.0,
                  x.seconds > 0 ? static_cast<double>(x.samples) / x.seconds * 1e-6 : 0.0, x.device_seconds,
                  x.copy_seconds, x.contribute_seconds, x.wait_seconds);
    }
  }
  if (resuming)
    std::printf("  resumed         from %s: %llu samples done before, %llu now\n", a.resume.c_str(),
                static_cast<unsigned long long>(st.resumed), static_cast<unsigned long long>(st.samples - st.resumed));
  if (checkpoints)
    std::printf("  checkpoints     %llu written to %s in %.3f s%s\n", static_cast<unsigned long long>(st.checkpoints),
                a.checkpoint.c_str(), st.checkpoint_seconds, checkpoint_error.empty() ? "" : " (the last one failed)");
  if (write) std::printf("  output          %s%s%s\n", output.c_str(), a.png.empty() ? "" : ", ", a.png.c_str());
  if (g_signal.load()) return 128 + g_signal.load();
  if (!checkpoint_error.empty()) {
    std::fprintf(stderr, "rayfilm: error: the last checkpoint could not be written: %s\n", checkpoint_error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

// The command line: its parser and what it fills in.
struct Cli {
  CLI::App app{
      "rayfilm: physically based rendering on any OpenCL device, with the image in host memory.\n"
      "Integrators write (color, pixel) records that stream to a film in host RAM, so any sample may\n"
      "land on any pixel and the image may be far larger than device memory (up to 65535x65535)."};
  RenderArgs a;
  rf::MergeArgs m;
  rf::DiffArgs diff_args;
  rf::ConvertArgs convert_args;
  std::vector<std::string> info_files;
  rf::FilmBenchOptions fb;
  CLI::App *devices = nullptr, *render = nullptr, *merge = nullptr, *bench_film = nullptr;
  CLI::App *diff = nullptr, *convert = nullptr, *info = nullptr;
  Cli();
};

Cli::Cli() {
  app.require_subcommand(1);
  app.set_version_flag("--version", "rayfilm 0.1");

  devices = app.add_subcommand("devices", "List the devices: the native CPU device and every OpenCL device");

  render = app.add_subcommand("render", "Render a scene");
  // An option given twice takes its last value, so that `render --resume FILE --spp 1024`
  // can override the arguments the checkpoint keeps.
  render->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  render->add_option("SCENE_FILE", a.scene_file,
                     "Scene file: Mitsuba 3 XML (the subset in docs/guide/scenes.md), or an OBJ/PLY mesh to look at");
  render->add_option("-D", a.defines, "Define a scene variable, name=value (overrides the file's <default>)");
  std::string scene_help = "Built-in scene:";
  for (const auto& n : rf::builtin_scene_names()) scene_help += " " + n;
  scene_help += " (default cornell-teapot)";
  render->add_option("--scene", a.scene_name, scene_help);
  render
      ->add_option("--integrator", a.integrator, "Integrator: " + integrator_help())
      ->capture_default_str();
  const CLI::Validator u64 = whole_number(0, UINT64_MAX), u32 = whole_number(0, UINT32_MAX);
  render
      ->add_option("--spp", a.spp,
                   "Samples per pixel, on average over the image (default 16); lt: light paths per pixel; ibpt: "
                   "one camera and one light path each; pssmlt, mmlt: mutations per pixel")
      ->check(u64);
  render->add_option("--samples", a.samples, "Total samples (paths) over the whole image (instead of --spp)")
      ->check(u64);
  render->add_option("--res", a.res, "Image size WxH, 1..65535 each (default: the scene file's film, else 512x512)");
  render->add_option("--max-depth", a.max_depth, "Maximum path segments (1 = emitters seen directly; -1: unlimited)")
      ->check(whole_number(-1, INT32_MAX))
      ->capture_default_str();
  render->add_flag("--hide-emitters", a.hide_emitters,
                   "The camera sees through area emitters and not the environment (Mitsuba's hide_emitters)");
  render->add_option("--filter", a.filter,
                     "Reconstruction filter: box, tent, gaussian (default: the scene file's, whose default is "
                     "Mitsuba's gaussian; box for built-in scenes and meshes)");
  render->add_option("--rr-depth", a.rr_depth, "Russian roulette from this depth on (default: off)")
      ->check(whole_number(0, INT32_MAX));
  render->add_option("--device", a.device,
                     "cpu (the native device), a device index or a name substring (default: the first GPU, else cpu)");
  render->add_option("--threads", a.threads, "Threads of the native CPU device (default: every core)")
      ->check(whole_number(0, rf::kMaxThreads));
  render->add_option("-o,--output", a.output,
                     "Output image: .exr (float32, with metadata), .pfm or .png (default SCENE.exr)");
  render->add_option("--png", a.png, "Also write a tone-mapped sRGB PNG here");
  render->add_flag("--no-output", a.no_output, "Write no image (benchmarks)");
  render->add_option("--exposure", a.exposure, "PNG exposure in stops")->check(exposure_stops())->capture_default_str();
  render->add_option("--seed", a.seed, "Scrambling seed of the sample sequence")->check(u32)->capture_default_str();
  render->add_option("--film", a.film, "Where records are added: host (the design), device (atomic baseline), discard")
      ->capture_default_str();
  render->add_option("--transfer", a.transfer, "Record transfer: auto, copy (second queue), map (shared memory)")
      ->capture_default_str();
  render->add_option("--image-sampler", a.image_sampler, "Image positions: sobol, or random (baseline)")
      ->capture_default_str();
  render->add_flag("--no-morton", a.no_morton, "Do not sort camera samples by Morton order (baseline)");
  render->add_flag("--no-huge-pages", a.no_huge_pages, "Back the host film with 4 KB pages (baseline)");
  render->add_option("--film-memory", a.film_memory,
                     "Memory the host film may take, e.g. 8G (default: what the system has available, less a "
                     "margin); a larger film is kept out of core, in bands on disk");
  render->add_option("--film-dir", a.film_dir,
                     "Directory for an out-of-core film's bands (default: the output's directory, else $TMPDIR or "
                     "/var/tmp)");
  render
      ->add_option("--film-threads", a.film_threads,
                   "Threads that add records into the host film (default: 1 on a CPU device, else every core but one)")
      ->check(whole_number(0, INT32_MAX));
  render
      ->add_option("--exr-compression", a.exr_compression,
                   "EXR compression: none, rle, zips, zip, piz (lossless), pxr24, b44, b44a, dwaa, dwab (lossy)")
      ->capture_default_str();
  render->add_flag("--exr-half", a.exr_half, "Write the EXR with 16-bit half channels (default float32)");
  render->add_option("--large-step", a.large_step, "pssmlt, mmlt: probability of a large step")
      ->check(finite_number())
      ->capture_default_str();
  render
      ->add_option("--bootstrap-samples", a.bootstrap,
                   "pssmlt, mmlt: samples that estimate the normalization and start the chains (default: an "
                   "eighth of the mutations, up to 131072)")
      ->check(u64);
  render
      ->add_option("--chains", a.chains,
                   "pssmlt, mmlt: Markov chains run in parallel (default: 64 per core on a CPU device, 16384 on "
                   "a GPU, as the staging ring holds)")
      ->check(u32);
  render->add_option("--staging-buffers", a.staging, "Staging buffers in the record ring (1..8)")
      ->check(whole_number(0, INT32_MAX))
      ->capture_default_str();
  render->add_option("--batch", a.batch, "Samples per batch (default: chosen for the device)")->check(u32);
  render->add_option("--time", a.time,
                     "Stop at a batch boundary once this much time is spent rendering (90, 90s, 2.5m, 1h, 1d) and "
                     "write what was done; the samples asked for are the most it renders (default: the scene "
                     "file's timeout, else none)");
  render->add_option("--checkpoint", a.checkpoint,
                     "Save the render to this file now and then (--checkpoint-every), when it is interrupted or "
                     "stopped by --time, and at its end, so that --resume can continue it");
  render->add_option("--checkpoint-every", a.checkpoint_every,
                     "Time between checkpoints (90, 90s, 2.5m, 1h; default 10m)");
  render->add_option("--resume", a.resume,
                     "Continue the render saved in this checkpoint: alone, with the arguments it was started with; "
                     "options given after it override those (--spp to render more, --time, -o); with a scene, the "
                     "render described must be the checkpoint's");
  render->add_option("--part", a.part,
                     "Render part K of N (K/N) of the samples: disjoint index ranges, added by `rayfilm merge`");
  render->add_option("--mpi-schedule", a.mpi_schedule,
                     "Under mpirun: dynamic (rank 0 hands out index ranges) or static (interleaved, no messages)")
      ->capture_default_str();
  render->add_flag("-q,--quiet", a.quiet, "No progress output");

  merge = app.add_subcommand("merge", "Add films of the same render's disjoint parts (--part) into one image");
  merge->add_option("FILMS", m.inputs, "EXR films written by rayfilm render (of one scene, size, integrator)")
      ->required();
  merge->add_option("-o,--output", m.output, "The merged image: .exr (mergeable again), .pfm or .png")->required();
  merge->add_option("--png", m.png, "Also write a tone-mapped sRGB PNG here");
  merge->add_option("--exposure", m.exposure, "PNG exposure in stops")->check(exposure_stops())->capture_default_str();
  merge->add_option("--exr-compression", m.exr_compression, "OpenEXR compression of the output")
      ->capture_default_str();
  merge->add_option("--film-memory", m.film_memory, "Host memory the merged film may use (as for render)");
  merge->add_option("--film-dir", m.film_dir, "Where an out-of-core merged film keeps its bands");
  merge->add_flag("-q,--quiet", m.quiet, "No progress output");

  diff = app.add_subcommand("diff", "Compare an image with a reference: means, errors, the largest difference");
  diff->add_option("IMAGE", diff_args.a, "The image (.exr, .pfm, .png, ...)")->required();
  diff->add_option("REFERENCE", diff_args.b, "The reference it is compared with")->required();
  diff->add_option("--error-image", diff_args.error_image,
                   "Write the per-pixel error in false colour (.png), or as values (.exr, .pfm)");
  diff->add_option("--error-scale", diff_args.error_scale,
                   "The error shown as white in the error image (default: the largest)")
      ->check(number_above(0, false));
  diff->add_option("--fail-above", diff_args.fail_above, "Exit 1 when the relative MSE is above this")
      ->check(number_above(0, true));
  convert = app.add_subcommand("convert", "Convert an image: .exr, .pfm, .png (tone mapped by --exposure)");
  convert->add_option("INPUT", convert_args.input, "The image to read")->required();
  convert->add_option("OUTPUT", convert_args.output, "The image to write (.exr, .pfm or .png)")->required();
  convert->add_option("--exposure", convert_args.exposure, "PNG exposure in stops")->check(exposure_stops());
  convert->add_option("--exr-compression", convert_args.exr_compression, "OpenEXR compression of the output")
      ->capture_default_str();
  convert->add_flag("--exr-half", convert_args.exr_half, "Write the EXR with 16-bit half channels");
  info = app.add_subcommand("info", "Show images' sizes, channels and metadata (rayfilm's render attributes)");
  info->add_option("FILES", info_files, "Images")->required();

  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of rayfilm's parts on this machine");
  bench->require_subcommand(1);
  bench_film = bench->add_subcommand(
      "film",
      "Host film throughput (records/s) by size, record order and method, against this machine's random "
      "read-modify-write rate");
  bench_film->add_option("--sizes", fb.sizes, "Film sizes, N or WxH (default 1024 4096 16384 32768x16384)")
      ->delimiter(',');
  bench_film->add_option("--records", fb.records, "Records per timed pass")->check(u64)->capture_default_str();
  bench_film->add_option("--repeat", fb.repeats, "Passes per measurement (the median is reported)")
      ->check(whole_number(0, INT32_MAX))
      ->capture_default_str();
  bench_film->add_option("--threads", fb.threads, "Threads of rayfilm's contribution (default: every core)")
      ->check(whole_number(0, rf::kMaxThreads));
  bench_film->add_flag("--json", fb.json, "JSON instead of a table");
}

int main(int argc, char** argv) {
  rf::World& world = rf::World::init(&argc, &argv);  // MPI, when started by mpirun or srun
  // A write past a file-size limit (ulimit -f) fails with an error to report, not a kill.
  std::signal(SIGXFSZ, SIG_IGN);
  catch_aborts();
  g_rendering = argc > 1 && std::string(argv[1]) == "render";  // every rank has the same arguments
  auto cli = std::make_unique<Cli>();
  try {
    cli->app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli->app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli->app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli->app.exit(e);
  } catch (const CLI::ParseError& e) {
    fail(kExitUsage, std::string(e.what()) + " (see rayfilm --help)");
  }
  // `render --resume FILE` without a scene: the checkpoint's arguments, then the ones given.
  if (cli->render->parsed() && !cli->a.resume.empty() && cli->a.scene_file.empty() && cli->a.scene_name.empty()) {
    std::vector<std::string> args;
    const std::string resume = cli->a.resume;
    try {
      args = rf::read_checkpoint(resume).args;
    } catch (const std::invalid_argument& e) {
      fail(kExitUsage, e.what());
    }
    // The render goes on in the file it was resumed from (cmd_render), not in the one it was
    // first checkpointed to: that may be newer work of which this file is an older copy.
    std::vector<std::string> kept;
    for (size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--checkpoint") {
        ++i;  // and its value
        continue;
      }
      kept.push_back(args[i]);
    }
    args = kept;
    int at = 1;
    while (at < argc && std::string(argv[at]) != "render") ++at;
    std::vector<std::string> all = {argv[0], "render"};
    all.insert(all.end(), args.begin(), args.end());
    for (int i = at + 1; i < argc; ++i) all.push_back(argv[i]);
    std::vector<char*> ptrs;
    for (std::string& v : all) ptrs.push_back(v.data());
    cli = std::make_unique<Cli>();
    try {
      cli->app.parse(static_cast<int>(ptrs.size()), ptrs.data());
    } catch (const CLI::ParseError& e) {
      fail(kExitUsage, "--resume " + resume + ": its arguments with the ones given: " + e.what());
    }
  }
  int rc = 0;
  try {
    if (cli->devices->parsed()) rc = cmd_devices();
    if (cli->bench_film->parsed()) rc = rf::bench_film(cli->fb);
    if (cli->render->parsed()) rc = cmd_render(cli->a, *cli->render);
    if (cli->merge->parsed()) rc = rf::cmd_merge(cli->m);
    if (cli->diff->parsed()) rc = rf::cmd_diff(cli->diff_args);
    if (cli->convert->parsed()) rc = rf::cmd_convert(cli->convert_args);
    if (cli->info->parsed()) rc = rf::cmd_info(cli->info_files);
  } catch (const std::invalid_argument& e) {
    fail(kExitUsage, e.what());
  } catch (const rf::DeviceError& e) {
    fail(kExitDevice, e.what());
  } catch (const std::bad_alloc&) {
    fail(1, "out of host memory");
  } catch (const std::exception& e) {
    fail(1, e.what());
  }
  world.finalize();
  return rc;
}
