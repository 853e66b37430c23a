// rf_sobol_host.cpp: the host's byte tables for sobol_bits_reversed() (rf_sobol.h), built from
// the Joe-Kuo matrix columns before main() runs, and its per-render scramble seeds. The OpenCL
// devices keep the bit loop and hash the seeds.
#include "shared/rf_sobol.h"

static_assert(RF_SOBOL_BITS == 32, "four byte tables cover 32 index bits");

uint rf_sobol_bytes[RF_SOBOL_DIMS * 4 * 256];
RfSobolSeeds rf_sobol_seeds;

void rf_sobol_prepare_seeds(uint seed) {
  rf_sobol_seeds.valid = 0;
  for (uint dim = 0; dim < RF_SOBOL_DIMS; ++dim) rf_sobol_seeds.dims[dim] = sobol_seed(seed, dim, 0u);
  rf_sobol_seeds.seed = seed;
  rf_sobol_seeds.valid = 1;
}

namespace {

struct BuildTables {
  BuildTables() {
    for (uint dim = 0; dim < RF_SOBOL_DIMS; ++dim)
      for (uint b = 0; b < 4; ++b) {
        uint* t = rf_sobol_bytes + dim * 1024u + b * 256u;
        const uint* col = rf_sobol_matrix_rev + dim * RF_SOBOL_BITS + 8u * b;
        t[0] = 0u;
        // v with its lowest set bit k cleared is already in the table: add column k
        for (uint v = 1; v < 256; ++v) t[v] = t[v & (v - 1u)] ^ col[__builtin_ctz(v)];
      }
  }
} build_tables;

}  // namespace
