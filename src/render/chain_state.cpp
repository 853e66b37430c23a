#include "render/chain_state.h"

#include <stdexcept>

namespace rf {
namespace {

// The buffers' names, as the passes bind them.
const char* const kSamples = "chain primary samples";
const char* const kProposed = "proposed primary samples";
const char* const kRecords = "chain records";
const char* const kProposedRecords = "proposed records";
const char* const kValues = "chain contributions";
const char* const kDepths = "chain path lengths";
const char* const kCounters = "chain acceptance counters";
const char* const kStarts = "chain start samples";
const char* const kBootRecords = "bootstrap records";
const char* const kBootValues = "bootstrap contributions";

// Counters per chain: large proposed, large accepted, small proposed, small accepted.
constexpr size_t kCountersPerChain = 4;

template <typename T>
void read(Backend& dev, const char* name, std::vector<T>& v, size_t n) {
  v.resize(n);
  dev.read_state(name, v.data(), n * sizeof(T));
}
template <typename T>
void write(Backend& dev, const char* name, const std::vector<T>& v) {
  dev.write_state(name, v.data(), v.size() * sizeof(T));
}

}  // namespace

std::vector<StateBuffer> chain_state_buffers(const ChainSizes& z) {
  const size_t c = z.chains, dims = z.dims, n = z.records, boot = z.bootstrap_batch;
  return {{kSamples, c * dims * sizeof(float)},
          {kProposed, c * dims * sizeof(float)},
          {kRecords, c * n * sizeof(float4)},
          {kProposedRecords, c * n * sizeof(float4)},
          {kValues, c * sizeof(float)},
          {kDepths, c * sizeof(int32_t)},
          {kCounters, kCountersPerChain * c * sizeof(uint32_t)},
          {kStarts, c * sizeof(uint64_t)},
          {kBootRecords, boot * n * sizeof(float4)},
          {kBootValues, boot * sizeof(float)}};
}

std::vector<PassDecl> chain_passes(bool mmlt) {
  return {{"mlt_bootstrap_kernel", "mlt bootstrap", {kBootRecords, kBootValues}},
          {"mlt_start_kernel", "mlt chain start", {kStarts, kDepths, kSamples, kRecords, kValues, kCounters}},
          {"mlt_step_kernel",
           mmlt ? "mmlt steps" : "pssmlt steps",
           {kSamples, kProposed, kRecords, kProposedRecords, kValues, kDepths, kCounters}}};
}

uint64_t chain_snapshot_bytes(uint64_t chains, uint64_t dims, uint64_t records) {
  return chains * (dims * sizeof(float) + records * sizeof(float4) + sizeof(float) + sizeof(int32_t) +
                   kCountersPerChain * sizeof(uint32_t));
}

ChainSnapshot read_chain_snapshot(Backend& dev, const ChainSizes& z) {
  const size_t c = z.chains;
  ChainSnapshot st;
  read(dev, kSamples, st.samples, c * z.dims);
  read(dev, kRecords, st.records, c * z.records);
  read(dev, kValues, st.values, c);
  read(dev, kDepths, st.depths, c);
  read(dev, kCounters, st.counters, kCountersPerChain * c);
  return st;
}

void write_chain_snapshot(Backend& dev, const ChainSizes& z, const ChainSnapshot& st) {
  const size_t c = z.chains;
  if (st.samples.size() != c * z.dims || st.records.size() != c * z.records || st.values.size() != c ||
      st.depths.size() != c || st.counters.size() != kCountersPerChain * c)
    throw std::invalid_argument("the saved chains' state does not fit " + std::to_string(c) + " chains of " +
                                std::to_string(z.dims) + " dimensions and " + std::to_string(z.records) + " records");
  write(dev, kSamples, st.samples);
  write(dev, kRecords, st.records);
  write(dev, kValues, st.values);
  write(dev, kDepths, st.depths);
  write(dev, kCounters, st.counters);
}

ChainCounters read_chain_counters(Backend& dev, const ChainSizes& z) {
  std::vector<uint32_t> v;
  read(dev, kCounters, v, kCountersPerChain * z.chains);
  ChainCounters k;
  for (size_t c = 0; c < z.chains; ++c) {
    k.large_proposed += v[kCountersPerChain * c];
    k.large_accepted += v[kCountersPerChain * c + 1];
    k.small_proposed += v[kCountersPerChain * c + 2];
    k.small_accepted += v[kCountersPerChain * c + 3];
  }
  return k;
}

void write_chain_starts(Backend& dev, const ChainSizes& z, const uint64_t* start, const int32_t* depth) {
  dev.write_state(kStarts, start, z.chains * sizeof(uint64_t));
  dev.write_state(kDepths, depth, z.chains * sizeof(int32_t));
}

void read_bootstrap_values(Backend& dev, uint32_t count, float* to) {
  dev.read_state(kBootValues, to, count * sizeof(float));
}

}  // namespace rf
