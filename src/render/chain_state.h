// chain_state.h: the Markov chains' state (rf_mlt.h) declared once: the buffers the chain
// passes bind on every device, what a checkpoint keeps of them, and the passes that use them.
// The devices allocate what is declared here and know nothing else of chains.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "device/backend.h"

namespace rf {

// The sizes the state follows: chains, the primary samples (dims) and records of one state,
// and the bootstrap items of one pass.
struct ChainSizes {
  uint32_t chains = 0, dims = 0, records = 0, bootstrap_batch = 0;
};

// The chains' acceptance counts, summed over the chains.
struct ChainCounters {
  uint64_t large_proposed = 0, large_accepted = 0, small_proposed = 0, small_accepted = 0;
};

// The chains' state between steps, as a checkpoint keeps it: the current state of every
// chain; the proposals are made afresh at each step. The file's order is this one.
struct ChainSnapshot {
  std::vector<float> samples;      // chains x dims primary samples
  std::vector<float4> records;     // chains x records records
  std::vector<float> values;       // the contribution I of each chain's state
  std::vector<int32_t> depths;     // path lengths (MMLT; 0 for PSSMLT)
  std::vector<uint32_t> counters;  // four per chain (ChainCounters' order)
};

// Every state buffer of the chain passes, with its size.
std::vector<StateBuffer> chain_state_buffers(const ChainSizes& z);
// The bootstrap, the chains' start and their steps, with the buffers each binds, in the
// order of their kernels' arguments (rf_mlt.cl). Indices into the list: the enum.
enum ChainPass { kChainBootstrap = 0, kChainStart = 1, kChainStep = 2 };
std::vector<PassDecl> chain_passes(bool mmlt);
// The bytes a snapshot of these sizes holds (the checkpoint's chain section, less its header).
uint64_t chain_snapshot_bytes(uint64_t chains, uint64_t dims, uint64_t records);

// The snapshot read from a device, and a device set to one (std::invalid_argument unless
// its sizes are z's). Both wait for the passes started.
ChainSnapshot read_chain_snapshot(Backend& dev, const ChainSizes& z);
void write_chain_snapshot(Backend& dev, const ChainSizes& z, const ChainSnapshot& state);
// The chains' counters summed (waits for the passes started).
ChainCounters read_chain_counters(Backend& dev, const ChainSizes& z);
// Start items and path lengths of every chain, for the start pass; the bootstrap's
// contributions of the last bootstrap pass (`count` of them).
void write_chain_starts(Backend& dev, const ChainSizes& z, const uint64_t* start, const int32_t* depth);
void read_bootstrap_values(Backend& dev, uint32_t count, float* to);

}  // namespace rf
