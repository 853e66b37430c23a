// failing_backend.h: a device for tests that fails on purpose (a lost GPU, CL_OUT_OF_RESOURCES).
#pragma once
#include <memory>

#include "device/backend.h"
#include "device/native_backend.h"

namespace rf {

// A device that fails at its `fail_at`-th pass that writes records and raises no alive flag (a
// camera pass or a chain step) with a DeviceError, as a lost GPU or CL_OUT_OF_RESOURCES would;
// otherwise the native device.
class FailingBackend final : public Backend {
 public:
  explicit FailingBackend(int fail_at, int threads = 0)
      : m_dev(open_backend(describe_native_device(threads), threads)), m_fail_at(fail_at) {}
  const DeviceDesc& desc() const override { return m_dev->desc(); }
  uint32_t default_batch(int slots) const override { return m_dev->default_batch(slots); }
  void begin(const CompiledScene& scene, const RfCamera& camera, const PassSetup& setup) override {
    m_dev->begin(scene, camera, setup);
  }
  void launch(const Launch& l) override {
    if (l.slot >= 0 && !l.alive) pass();
    m_dev->launch(l);
  }
  void read_state(const std::string& name, void* to, size_t bytes) override { m_dev->read_state(name, to, bytes); }
  void write_state(const std::string& name, const void* from, size_t bytes) override {
    m_dev->write_state(name, from, bytes);
  }
  bool alive(int bounce) override { return m_dev->alive(bounce); }
  const float4* wait_records(int slot, uint32_t count) override { return m_dev->wait_records(slot, count); }
  void release(int slot) override { m_dev->release(slot); }
  std::vector<float> end() override { return m_dev->end(); }
  DeviceStats stats() const override { return m_dev->stats(); }

 private:
  void pass() {
    if (++m_passes == m_fail_at) throw DeviceError("clEnqueueNDRangeKernel returned CL_OUT_OF_RESOURCES (-5)");
  }
  std::unique_ptr<Backend> m_dev;
  int m_fail_at, m_passes = 0;
};

}  // namespace rf
