/* rf_sobol.h: the scrambled Sobol sequence that drives every sample (DESIGN section 5).
 *
 * A sample has a 64-bit global index i. Its point in dimension d is the Joe-Kuo Sobol point
 * of the low 32 bits of i, Owen-scrambled with a seed derived from (render seed, d, high 32
 * bits of i): each block of 2^32 indices is an independently scrambled copy of the sequence.
 * Dimensions beyond the table are pseudo-random hashes of (seed, i, d).
 */
#ifndef RF_SOBOL_H
#define RF_SOBOL_H
#include "rf_platform.h"
#include "rf_rng.h"
#include "rf_sobol_table.h"

/* Unscrambled Sobol point of index i (direct, not Gray-code, order) in dimension dim, as 32
   fixed-point bits, bit-reversed (see the table): the XOR of the matrix columns of the set bits
   of i. Branchless over the set bits of i. */
RF_FN uint sobol_bits_reversed_loop(uint i, uint dim) {
  uint r = 0u;
  RF_CONSTANT_TABLE_PTR uint* m = rf_sobol_matrix_rev + dim * RF_SOBOL_BITS;
  for (uint k = 0u; i != 0u; i >>= 1, ++k) r ^= m[k] & (0u - (i & 1u));
  return r;
}
#if RF_DEVICE
RF_FN uint sobol_bits_reversed(uint i, uint dim) { return sobol_bits_reversed_loop(i, dim); }
#else
/* Host: the same XOR from byte tables, four lookups instead of a loop over up to 32 bits
   (rf_sobol_host.cpp builds them at start-up; the loop was a quarter of the native device's
   time, docs/devices.md). Entry [dim][b][v] is the XOR of the columns 8b..8b+7 selected by v. */
extern uint rf_sobol_bytes[RF_SOBOL_DIMS * 4 * 256];
RF_FN uint sobol_bits_reversed(uint i, uint dim) {
  const uint* t = rf_sobol_bytes + dim * 1024u;
  return t[i & 255u] ^ t[256u + ((i >> 8) & 255u)] ^ t[512u + ((i >> 16) & 255u)] ^ t[768u + (i >> 24)];
}
#endif

RF_FN uint reverse_bits_u32(uint x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

/* Nested uniform (Owen) scrambling by hashing: Burley, "Practical Hash-based Owen Scrambling"
   (JCGT 2020), section 3. The Laine-Karras permutation acts on bit-reversed values, so each
   bit is flipped depending only on the bits above it, which is exactly Owen's scramble. */
RF_FN uint laine_karras_permutation(uint x, uint seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}
RF_FN uint owen_scramble(uint x, uint seed) {
  return reverse_bits_u32(laine_karras_permutation(reverse_bits_u32(x), seed));
}
/* The same on an already reversed value. */
RF_FN uint owen_scramble_reversed(uint x_rev, uint seed) {
  return reverse_bits_u32(laine_karras_permutation(x_rev, seed));
}
/* The unscrambled point as fixed-point bits (the Joe-Kuo reference values). */
RF_FN uint sobol_bits(uint i, uint dim) { return reverse_bits_u32(sobol_bits_reversed(i, dim)); }

RF_FN uint sobol_seed(uint seed, uint dim, uint index_hi) { return hash_combine(hash_combine(seed, dim), index_hi); }
#if !RF_DEVICE
/* Host: the scramble seeds of every table dimension for one render seed and the first block
   of 2^32 indices, computed once per render (rf_sobol_prepare_seeds, called by the native
   device before its passes, never while they run) instead of twice per sample value. A
   query for another seed or index block computes its seed as the devices do. */
typedef struct {
  uint seed;
  int valid;
  uint dims[RF_SOBOL_DIMS];
} RfSobolSeeds;
extern RfSobolSeeds rf_sobol_seeds;
void rf_sobol_prepare_seeds(uint seed);
#endif

/* The sample of index `index` in dimension `dim`, in [0,1). */
RF_FN_HOT float sobol_sample(rf_u64 index, uint dim, uint seed) {
  uint lo = (uint)(index & 0xFFFFFFFFu);
  uint hi = (uint)(index >> 32);
  if (dim < RF_SOBOL_DIMS) {
#if RF_DEVICE
    const uint scramble = sobol_seed(seed, dim, hi);
#else
    const uint scramble = rf_sobol_seeds.valid && seed == rf_sobol_seeds.seed && hi == 0u ? rf_sobol_seeds.dims[dim]
                                                                                          : sobol_seed(seed, dim, hi);
#endif
    return u32_to_unit_float(owen_scramble_reversed(sobol_bits_reversed(lo, dim), scramble));
  }
  return u32_to_unit_float(hash_combine(hash_combine(hash_combine(seed, dim), lo), hi));
}

/* A sampler is a sample index plus the next dimension to consume, or (pss != 0) a vector of
   primary samples that a Markov chain owns (rf_mlt.h): the same path code reads either. */
typedef struct {
  rf_u64 index;
  uint dim;
  uint seed;
  RF_GLOBAL const float* pss;
} RfSampler;

RF_FN RfSampler sampler_make(rf_u64 index, uint seed, uint first_dim) {
  RfSampler s;
  s.index = index;
  s.dim = first_dim;
  s.seed = seed;
  s.pss = 0;
  return s;
}
/* A sampler over a primary-sample vector: dimension d reads pss[d]. */
RF_FN RfSampler sampler_make_pss(RF_GLOBAL const float* pss, uint first_dim) {
  RfSampler s = sampler_make(0u, 0u, first_dim);
  s.pss = pss;
  return s;
}
RF_FN_HOT float sampler_get(RfSampler* s, uint dim) {
  if (s->pss) return s->pss[dim];
  return sobol_sample(s->index, dim, s->seed);
}
RF_FN_HOT float sampler_next(RfSampler* s) {
  float v = sampler_get(s, s->dim);
  s->dim += 1u;
  return v;
}

/* Image-plane position of a sample over the whole image (DESIGN M1, M2), in pixels.
   random != 0 selects the pseudo-random baseline (--image-sampler random). */
RF_FN float2 image_position(rf_u64 index, uint seed, int random, int width, int height) {
  float u, v;
  if (random) {
    uint h = hash_combine(hash_combine(hash_u32(seed ^ 0x5bd1e995u), (uint)(index & 0xFFFFFFFFu)), (uint)(index >> 32));
    u = u32_to_unit_float(h);
    v = u32_to_unit_float(hash_u32(h ^ 0x68e31da4u));
  } else {
    u = sobol_sample(index, 0u, seed);
    v = sobol_sample(index, 1u, seed);
  }
  return make_float2(u * (float)width, v * (float)height);
}

/* The pixel a film position lands in. Float rounding of u * width can reach width itself for
   wide images, so the index is clamped. */
RF_FN uint image_pixel(float pos, int size) {
  uint p = (uint)pos;
  return p < (uint)size ? p : (uint)(size - 1);
}

#endif
