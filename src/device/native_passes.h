// native_passes.h: the native device's passes. Each is the host's counterpart of one OpenCL
// kernel (src/kernels/), found by the kernel's name, run by the native backend over chunks of
// a launch's items on its worker threads. A new pass is one entry in native_passes.cpp (or a
// register_native_pass call); the backend itself does not change.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "device/backend.h"
#include "shared/rf_scene_view.h"
#include "shared/rf_types.h"

namespace rf {

class EmbreeScene;

// Per-thread scratch memory for the passes' wavefront state, kept between chunks and passes:
// only worker `thread` touches its own, so it needs no lock.
class NativeScratch {
 public:
  explicit NativeScratch(int threads) : m_threads(static_cast<size_t>(threads)) {}
  // At least `bytes` for `thread`, aligned for any of the passes' types.
  void* get(int thread, size_t bytes);

 private:
  static constexpr size_t kAlign = 64;
  struct Free {
    void operator()(std::byte* p) const { ::operator delete[](p, std::align_val_t{kAlign}); }
  };
  struct Block {
    std::unique_ptr<std::byte[], Free> data;
    size_t bytes = 0;
  };
  std::vector<Block> m_threads;
};

// What a pass's chunk sees: the arguments of RF_PASS_ARGS (rf_scene_args.cl) as host
// pointers, and the workers' scratch memory for its wavefront state.
struct NativePassArgs {
  const RfSceneView* view = nullptr;
  const RfCamera* camera = nullptr;
  const EmbreeScene* rays = nullptr;  // packet queries (the view's engine answers single rays)
  const Launch* launch = nullptr;
  const uint32_t* order = nullptr;  // launch->ordered: the items' Morton order; else nullptr
  float4* records = nullptr;        // the slot's records, or nullptr
  const std::vector<void*>* state = nullptr;  // the declared state buffers, in PassDecl order
  NativeScratch* scratch = nullptr;

  template <typename T>
  T* buffer(size_t i) const {
    return static_cast<T*>((*state)[i]);
  }
  // The thread's scratch as a T (a plain struct of arrays).
  template <typename T>
  T& scratch_as(int thread) const {
    return *static_cast<T*>(scratch->get(thread, sizeof(T)));
  }
};

// A pass over items [begin, end) of a launch on worker `thread`; returns whether an item is
// still alive afterwards (passes that raise alive flags).
using NativePassFn = bool (*)(const NativePassArgs& a, uint32_t begin, uint32_t end, int thread);

// The pass for an OpenCL kernel's name; nullptr where the native device has none.
NativePassFn find_native_pass(const std::string& kernel);
// Adds (or replaces) a pass, e.g. one a test defines.
void register_native_pass(const std::string& kernel, NativePassFn fn);

}  // namespace rf
