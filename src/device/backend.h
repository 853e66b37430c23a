// backend.h: the device seam. A backend runs the integrators' passes over ranges of sample
// indices and hands back the records they write; render() (src/render/) drives any backend
// through this interface alone and holds no device type. docs/devices.md says what a device
// must provide. Two exist: OpenCL (any OpenCL device: a GPU, or the CPU through PoCL) and
// native (the host's cores running the shared kernel code, with Embree for ray queries).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "device/device_error.h"
#include "scene/scene.h"
#include "shared/rf_types.h"

namespace rf {

class Film;

// Where records are added (DESIGN section 4 and its baselines).
enum class FilmMode { Host, Device, Discard };
// How records reach the host (an OpenCL device's choice; the native device writes host memory).
enum class TransferMode { Auto, Copy, Map };
const char* film_mode_name(FilmMode m);
const char* transfer_mode_name(TransferMode m);

// A device as `rayfilm devices` lists it and --device selects it.
struct DeviceDesc {
  int index = 0;               // position in list_all_devices()
  std::string kind;            // "native" or "opencl"
  std::string name;            // the device
  std::string platform;        // the OpenCL platform, or "rayfilm native"
  std::string type;            // "GPU", "CPU", "accelerator", "other"
  unsigned compute_units = 0;  // cores, or OpenCL compute units
  uint64_t global_mem = 0;
  uint64_t max_alloc = 0;
  bool is_gpu = false;
  std::string details;          // one line: version, driver, instruction set, ...
  int opencl_index = -1;        // for kind "opencl": the index among OpenCL devices
  bool own_ray_engine = false;  // traces without rayfilm's BVH (compile_scene's own_bvh false)
};

// What one render asks of a device, fixed before its first pass.
struct PassSetup {
  uint32_t batch = 0;  // samples (or light paths) per pass, at most
  int slots = 3;       // staging slots in the record ring
  FilmMode film = FilmMode::Host;
  TransferMode transfer = TransferMode::Auto;
  bool camera_paths = false;  // the integrator traces camera paths (needs the sort when morton)
  bool light_paths = false;   // ... light paths (needs their state between bounces)
  bool morton = true;
  bool random_image = false;
  uint32_t seed = 0;
  // Markov chains (PSSMLT, MMLT: render/markov.cpp), when chains > 0: each chain's state is
  // chain_dims primary samples and chain_records records, twice (current, proposed).
  uint32_t chains = 0;
  uint32_t chain_dims = 0;
  uint32_t chain_records = 0;
  uint32_t bootstrap_batch = 0;  // bootstrap items per chain_bootstrap call, at most
};

// The chains' acceptance counts, summed over the chains.
struct ChainCounters {
  uint64_t large_proposed = 0, large_accepted = 0, small_proposed = 0, small_accepted = 0;
};
// Sums the chains' counters as the kernels keep them: four per chain, in that order.
inline ChainCounters sum_chain_counters(const uint32_t* counters, size_t chains) {
  ChainCounters k;
  for (size_t c = 0; c < chains; ++c) {
    k.large_proposed += counters[4 * c];
    k.large_accepted += counters[4 * c + 1];
    k.small_proposed += counters[4 * c + 2];
    k.small_accepted += counters[4 * c + 3];
  }
  return k;
}

// The chains' state between steps (rf_mlt.h), as a checkpoint keeps it: the current state of
// every chain; the proposals are made afresh at each step.
struct ChainSnapshot {
  std::vector<float> samples;      // chains x chain_dims primary samples
  std::vector<float4> records;     // chains x chain_records records
  std::vector<float> values;       // the contribution I of each chain's state
  std::vector<int32_t> depths;     // path lengths (MMLT; 0 for PSSMLT)
  std::vector<uint32_t> counters;  // four per chain (ChainCounters' order)
};

// Throws std::invalid_argument unless `state` has the sizes of setup's chains.
void check_snapshot_sizes(const ChainSnapshot& state, const PassSetup& setup);

// What a device measured of itself, for the summary.
struct DeviceStats {
  double device_seconds = 0;                                  // compute time of the passes
  std::vector<std::pair<std::string, double>> stage_seconds;  // the same, by stage, first-seen order
  double copy_seconds = 0;                                    // record copies (or maps) to the host
  double build_seconds = 0;                                   // kernels (OpenCL) or ray-query structure (native)
  bool from_cache = false;                                    // OpenCL kernels from the binary cache
  TransferMode transfer = TransferMode::Auto;                 // the transfer actually used
  size_t staging_bytes = 0;
  size_t sampling_bytes = 0;  // sort buffers, light path state
  size_t scene_bytes = 0;
  size_t device_film_bytes = 0;
  uint64_t device_film_rejected = 0;  // --film device: records outside the image or not finite
  void add_stage(const std::string& stage, double seconds);
};

// One device, driven by render(): begin(), then passes into staging slots, each slot waited
// for and released in the order the passes were started, then end().
class Backend {
 public:
  virtual ~Backend() = default;
  virtual const DeviceDesc& desc() const = 0;
  // Samples per pass that keep this device busy with `slots` staging slots of at most
  // kMaxStagingBytes in all.
  virtual uint32_t default_batch(int slots) const = 0;
  // Uploads the scene and allocates what the passes need. Throws std::invalid_argument for a
  // setup the device cannot run (a device film larger than its memory), DeviceError on failure.
  virtual void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) = 0;
  // Starts a camera pass over samples [bp.index_base, + bp.count) that writes one record per
  // sample into staging slot `slot` (PT; IBPT's camera paths with bp.mis).
  virtual void camera_pass(int slot, const RfBatchParams& bp) = 0;
  // Starts bounce bp.bounce of the light paths of the batch (bounce 0 starts them), at most one
  // record per path into `slot`.
  virtual void light_pass(int slot, const RfBatchParams& bp) = 0;
  // Whether any light path of the current batch went on after bounce `bounce` (blocks until
  // known; render() asks a few bounces behind the one it starts).
  virtual bool light_paths_alive(int bounce) = 0;
  // Markov chains (setup.chains > 0; rf_mlt.h has the kernels' bodies):
  // Evaluates bootstrap items [bp.index_base, + cp.count) (cp.count <= setup.bootstrap_batch)
  // and writes their contributions to `values` (blocks until done).
  virtual void chain_bootstrap(const RfBatchParams& bp, const RfChainParams& cp, float* values) = 0;
  // Starts chain c at bootstrap sample start[c] with path length depth[c] (MMLT; 0 for PSSMLT).
  virtual void chain_start(const RfBatchParams& bp, const RfChainParams& cp, const uint64_t* start,
                           const int32_t* depth) = 0;
  // Starts steps cp.step .. cp.step + cp.steps - 1 of every chain: 2 x chain_records records per
  // chain and step into `slot` (mlt_run_chain's layout).
  virtual void chain_step(int slot, const RfBatchParams& bp, const RfChainParams& cp) = 0;
  // The acceptance counts of the steps run so far (blocks until they are done).
  virtual ChainCounters chain_counters() = 0;
  // The chains' state after the steps started so far (blocks until they are done), and the
  // chains set to a saved state instead of chain_start (a resumed render).
  virtual ChainSnapshot chain_snapshot() = 0;
  virtual void chain_restore(const ChainSnapshot& state) = 0;
  // Blocks until the records of `slot` are readable on the host and returns them, or nullptr
  // where the film mode consumed them on the device (device, discard).
  virtual const float4* wait_records(int slot, uint32_t count) = 0;
  // The host is done with the records of `slot`: the next pass may write it.
  virtual void release(int slot) = 0;
  // Finishes every pass; with --film device adds the device's image into `film`.
  virtual void end(Film& film) = 0;
  virtual DeviceStats stats() const = 0;
};

// The most staging memory the ring may use (the paper's 8-16 MB).
constexpr size_t kMaxStagingBytes = size_t{16} << 20;

// The largest power of two not above v (at least 1, at most 2^31): batch sizes keep Sobol's
// strata whole.
inline uint32_t pow2_floor(uint64_t v) {
  uint32_t p = 1;
  while (static_cast<uint64_t>(p) * 2 <= v && p < (1u << 31)) p *= 2;
  return p;
}

// Every device of this machine: the native CPU device first, then the OpenCL devices (none
// where no OpenCL platform is installed).
std::vector<DeviceDesc> list_all_devices();
// `spec` empty: the first GPU, else the native CPU device. Otherwise "cpu" (or "native"), an
// index into the list, or a case-insensitive substring of a device or platform name. Throws
// std::invalid_argument naming `flag` (the option as the caller spells it).
DeviceDesc select_device_desc(const std::vector<DeviceDesc>& devices, const std::string& spec,
                              const std::string& flag = "--device");
// `spec` "all": every GPU and accelerator and the CPU once (the native device; OpenCL CPU
// devices would share its cores); a comma-separated list: each item as above (a device may be named
// twice: two queues on one device). Else the one device select_device_desc picks.
std::vector<DeviceDesc> select_device_descs(const std::vector<DeviceDesc>& devices, const std::string& spec,
                                            const std::string& flag = "--device");
// Opens a device. `threads` applies to the native device (0: every core).
std::unique_ptr<Backend> open_backend(const DeviceDesc& desc, int threads = 0);

}  // namespace rf
