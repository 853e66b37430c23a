/* rf_rng.h: stateless integer hashes; the pseudo-random fallback for dimensions beyond the
   Sobol table and for the `--image-sampler random` baseline. */
#ifndef RF_RNG_H
#define RF_RNG_H
#include "rf_platform.h"

/* A 32-bit integer finalizer (the "lowbias32" hash of Chris Wellons' hash prospector). */
RF_FN uint hash_u32(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
RF_FN uint hash_combine(uint seed, uint v) { return hash_u32(seed ^ (v + 0x9e3779b9u + (seed << 6) + (seed >> 2))); }

/* [0,1) from the top 24 bits, so that the result is never 1.0f. */
RF_FN float u32_to_unit_float(uint x) { return (float)(x >> 8) * (1.0f / 16777216.0f); }

#endif
