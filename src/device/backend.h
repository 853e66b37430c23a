// backend.h: the device seam. A backend runs declared passes (kernels) over ranges of items
// and hands back the records they write; the render drivers (src/render/) drive any backend
// through this interface alone and hold no device type, and no backend knows an integrator.
// docs/devices.md says what a device must provide. Two exist: OpenCL (any OpenCL device: a GPU, or the CPU through PoCL) and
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

// Where records are added (docs/design.md section 4 and its baselines).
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

// A buffer the passes of one render keep on the device between passes (light paths' state
// between bounces, the Markov chains' state): the integrator declares it, the device allocates
// it at begin() and binds it to the passes that name it; read_state and write_state move it.
struct StateBuffer {
  std::string name;
  size_t bytes = 0;
};

// A pass an integrator launches: a kernel over a range of items (sample indices, bootstrap
// items, chains). `kernel` names the OpenCL kernel and the native device's pass
// (device/native_passes.cpp); `stage` is what the statistics call its time. Its arguments
// are, in this order, the scene, the camera, RfBatchParams, RfChainParams, the items' order,
// the record slot, the alive flags, then `state`, the state buffers it binds
// (docs/devices.md, "Passes and state").
struct PassDecl {
  std::string kernel;
  std::string stage;
  std::vector<std::string> state;
};

// What one render asks of a device, fixed before its first pass: the record ring, the film
// and transfer modes, the Morton order's inputs, and what the integrator declared.
struct PassSetup {
  uint32_t batch = 0;  // records per staging slot, at most
  int slots = 3;       // staging slots in the record ring
  FilmMode film = FilmMode::Host;
  TransferMode transfer = TransferMode::Auto;
  bool ordered = false;  // some pass visits its items in the Morton order of their pixels
  bool random_image = false;  // the image positions the order sorts (rf_sobol.h, image_position)
  uint32_t seed = 0;
  // The seeds the passes' samplers use (at most RF_SOBOL_PREPARED_SEEDS), which a device may
  // prepare for the render (the native device's Sobol scramble seeds).
  std::vector<uint32_t> sampler_seeds;
  std::vector<StateBuffer> state;
  std::vector<PassDecl> passes;
};

// One launch of a declared pass.
struct Launch {
  int pass = 0;         // index into PassSetup::passes
  uint32_t items = 0;   // work-items: bp.index_base + [0, items) for sample passes
  int slot = -1;        // the staging slot it writes records into; -1: none
  uint32_t records = 0;  // records it writes there
  bool ordered = false;  // its items in the Morton order of sample bp.index_base + j's pixel
  bool alive = false;    // it raises flag bp.bounce % RF_ALIVE_SLOTS when an item goes on
  uint32_t item_samples = 1;  // samples one item runs (a chain's steps): the devices' grain
  bool spread = false;  // few long items (one per chain): spread over the compute units
  RfBatchParams bp{};
  RfChainParams cp{};
};

// What a device measured of itself, for the summary.
struct DeviceStats {
  double device_seconds = 0;                                  // compute time of the passes
  std::vector<std::pair<std::string, double>> stage_seconds;  // the same, by stage, first-seen order
  double copy_seconds = 0;                                    // record copies (or maps) to the host
  double build_seconds = 0;                                   // kernels (OpenCL) or ray-query structure (native)
  bool from_cache = false;                                    // OpenCL kernels from the binary cache
  TransferMode transfer = TransferMode::Auto;                 // the transfer actually used
  size_t staging_bytes = 0;
  size_t sampling_bytes = 0;  // sort buffers and the declared state
  size_t scene_bytes = 0;
  size_t device_film_bytes = 0;
  uint64_t device_film_rejected = 0;  // --film device: records outside the image or not finite
  void add_stage(const std::string& stage, double seconds);
};

// One device, driven by the render drivers (src/render/): begin(), then launches, each
// record slot waited for and released in the order the launches were started, then end().
// The device knows no integrator: every pass is a declared kernel over items.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual const DeviceDesc& desc() const = 0;
  // Samples per pass that keep this device busy with `slots` staging slots of at most
  // kMaxStagingBytes in all.
  virtual uint32_t default_batch(int slots) const = 0;
  // Uploads the scene, builds the declared passes and allocates the ring and the state. Throws
  // std::invalid_argument for a setup the device cannot run (a device film larger than its
  // memory, a pass it does not have), DeviceError on failure.
  virtual void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) = 0;
  // Starts a pass (Launch).
  virtual void launch(const Launch& l) = 0;
  // Copies `bytes` of state buffer `name` from offset 0 to the host, after every pass started
  // (blocks until they are done); write_state sets it before the next pass.
  virtual void read_state(const std::string& name, void* to, size_t bytes) = 0;
  virtual void write_state(const std::string& name, const void* from, size_t bytes) = 0;
  // Whether a pass that raised alive flags saw an item go on at bounce `bounce` (blocks until
  // known; the driver asks a few bounces behind the one it starts).
  virtual bool alive(int bounce) = 0;
  // Blocks until the records of `slot` are readable on the host and returns them, or nullptr
  // where the film mode consumed them on the device (device, discard).
  virtual const float4* wait_records(int slot, uint32_t count) = 0;
  // The host is done with the records of `slot`: the next pass may write it.
  virtual void release(int slot) = 0;
  // Finishes every pass. With --film device returns the device's image (width x height RGBA
  // sums, what the records added), else an empty one.
  virtual std::vector<float> end() = 0;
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
