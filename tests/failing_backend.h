// failing_backend.h: a device for tests that fails on purpose (a lost GPU, CL_OUT_OF_RESOURCES).
#pragma once
#include <memory>

#include "device/backend.h"
#include "device/native_backend.h"

namespace rf {

// A device that fails at its `fail_at`-th pass (camera or chain step) with a DeviceError, as a
// lost GPU or CL_OUT_OF_RESOURCES would; otherwise the native device.
class FailingBackend final : public Backend {
 public:
  explicit FailingBackend(int fail_at, int threads = 0)
      : m_dev(open_backend(describe_native_device(threads), threads)), m_fail_at(fail_at) {}
  const DeviceDesc& desc() const override { return m_dev->desc(); }
  uint32_t default_batch(int slots) const override { return m_dev->default_batch(slots); }
  void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) override {
    m_dev->begin(scene, camera, setup);
  }
  void camera_pass(int slot, const RfBatchParams& bp) override {
    pass();
    m_dev->camera_pass(slot, bp);
  }
  void light_pass(int slot, const RfBatchParams& bp) override { m_dev->light_pass(slot, bp); }
  bool light_paths_alive(int bounce) override { return m_dev->light_paths_alive(bounce); }
  void chain_bootstrap(const RfBatchParams& bp, const RfChainParams& cp, float* values) override {
    m_dev->chain_bootstrap(bp, cp, values);
  }
  void chain_start(const RfBatchParams& bp, const RfChainParams& cp, const uint64_t* start,
                   const int32_t* depth) override {
    m_dev->chain_start(bp, cp, start, depth);
  }
  void chain_step(int slot, const RfBatchParams& bp, const RfChainParams& cp) override {
    pass();
    m_dev->chain_step(slot, bp, cp);
  }
  ChainCounters chain_counters() override { return m_dev->chain_counters(); }
  ChainSnapshot chain_snapshot() override { return m_dev->chain_snapshot(); }
  void chain_restore(const ChainSnapshot& state) override { m_dev->chain_restore(state); }
  const float4* wait_records(int slot, uint32_t count) override { return m_dev->wait_records(slot, count); }
  void release(int slot) override { m_dev->release(slot); }
  void end(Film& film) override { m_dev->end(film); }
  DeviceStats stats() const override { return m_dev->stats(); }

 private:
  void pass() {
    if (++m_passes == m_fail_at) throw DeviceError("clEnqueueNDRangeKernel returned CL_OUT_OF_RESOURCES (-5)");
  }
  std::unique_ptr<Backend> m_dev;
  int m_fail_at, m_passes = 0;
};

}  // namespace rf
