// program.h: kernel programs built from the sources embedded at build time, with an on-disk
// cache of device binaries keyed by a hash of source, options and device.
#pragma once
#include <string>

#include "device/device.h"

namespace rf {

struct EmbeddedSource {
  const char* name;
  const char* text;
};
extern const EmbeddedSource k_embedded_sources[];
extern const size_t k_num_embedded_sources;

// The embedded file `name` with its `#include "x"` lines replaced by the embedded files,
// recursively, each at most once (include guards make the rest moot).
std::string flatten_source(const std::string& name);

struct ProgramStats {
  bool from_cache = false;
  double seconds = 0.0;
};

// Builds the embedded program `name` for `ctx`'s device. The cache lives in
// $RAYFILM_CACHE_DIR, else $XDG_CACHE_HOME/rayfilm, else ~/.cache/rayfilm; RAYFILM_CACHE_DIR=off
// disables it. Build errors throw DeviceError with the build log.
Program build_program(const DeviceContext& ctx, const std::string& name, const std::string& options = "",
                      ProgramStats* stats = nullptr);

Kernel create_kernel(cl_program p, const char* name);

// Work-items per work-group of enqueue_items' launches. A fixed size, rather than the
// implementation's choice (which follows the item count), keeps one compiled variant per
// kernel: PoCL compiles a kernel again for every work-group size it meets, 1.4 s per kernel
// on a 2-core machine, so every new image size or sample count paid that (docs/devices.md,
// "Work-group size").
constexpr size_t kGroupItems = 64;

// Enqueues the 1-D kernel `k` on `q` over `n` work-items in groups of kGroupItems (fewer if
// the kernel allows fewer), the last group padded: `k` must return at once for ids >= n.
// `done` receives the launch's event.
void enqueue_items(cl_command_queue q, cl_kernel k, size_t n, cl_event* done);

// Sets kernel arguments in order: set_args(k, a, b, c) sets args 0, 1, 2.
template <typename... Args>
void set_args(cl_kernel k, const Args&... args) {
  cl_uint i = 0;
  (
      [&] {
        RF_CL_CHECK(clSetKernelArg(k, i, sizeof(args), &args));
        ++i;
      }(),
      ...);
}

// A __local argument of `bytes` bytes.
inline void set_local_arg(cl_kernel k, cl_uint index, size_t bytes) {
  RF_CL_CHECK(clSetKernelArg(k, index, bytes, nullptr));
}

}  // namespace rf
