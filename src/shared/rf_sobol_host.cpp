// rf_sobol_host.cpp: the host's byte tables for sobol_bits_reversed() (rf_sobol.h), built from
// the Joe-Kuo matrix columns before main() runs (constant: the same for every render), and the
// preparation of a render's scramble seeds. The OpenCL devices keep the bit loop and hash the seeds.
#include "shared/rf_sobol.h"

static_assert(RF_SOBOL_BITS == 32, "four byte tables cover 32 index bits");

uint rf_sobol_bytes[4 * 256 * RF_SOBOL_DIMS];
void sobol_prepare_seeds(RfSobolSeeds* out, uint camera_seed, uint light_seed) {
  const uint seeds[RF_SOBOL_PREPARED_SEEDS] = {camera_seed, light_seed};
  for (int k = 0; k < RF_SOBOL_PREPARED_SEEDS; ++k) {
    for (uint dim = 0; dim < RF_SOBOL_DIMS; ++dim) out->dims[k][dim] = sobol_seed(seeds[k], dim, 0u);
    out->seed[k] = seeds[k];
  }
}

namespace {

struct BuildTables {
  BuildTables() {
    for (uint dim = 0; dim < RF_SOBOL_DIMS; ++dim)
      for (uint b = 0; b < 4; ++b) {
        uint* t = rf_sobol_bytes + b * 256u * RF_SOBOL_DIMS + dim;  // t[v * RF_SOBOL_DIMS]: entry v
        const uint* col = rf_sobol_matrix_rev + dim * RF_SOBOL_BITS + 8u * b;
        t[0] = 0u;
        // v with its lowest set bit k cleared is already in the table: add column k
        for (uint v = 1; v < 256; ++v) t[v * RF_SOBOL_DIMS] = t[(v & (v - 1u)) * RF_SOBOL_DIMS] ^ col[__builtin_ctz(v)];
      }
  }
} build_tables;

}  // namespace

