/* rf_sobol.h: the scrambled Sobol sequence that drives every sample (docs/design.md section 5).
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
   time, docs/devices.md). Entry [b][v][dim] is the XOR of the columns 8b..8b+7 of dimension
   dim selected by v: the dimensions of one byte value lie side by side, so that sobol_block()
   reads those of consecutive dimensions with one vector load. */
extern uint rf_sobol_bytes[4 * 256 * RF_SOBOL_DIMS];
RF_FN uint sobol_bits_reversed(uint i, uint dim) {
  const uint* t = rf_sobol_bytes + dim;
  return t[(i & 255u) * RF_SOBOL_DIMS] ^ t[(256u + ((i >> 8) & 255u)) * RF_SOBOL_DIMS] ^
         t[(512u + ((i >> 16) & 255u)) * RF_SOBOL_DIMS] ^ t[(768u + (i >> 24)) * RF_SOBOL_DIMS];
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
/* Host: the scramble seeds of every table dimension for the first block of 2^32 indices and
   two render seeds (a render's camera paths and light paths salt it differently, rf_lt.h),
   computed once per render (the native device's begin(), into the render's scene view)
   instead of twice per sample value. Each render holds its own: two renders with different
   seeds at once never see each other's. A query for another seed or index block, or a
   sampler without them, computes its seed as the devices do. */
#define RF_SOBOL_PREPARED_SEEDS 2
typedef struct {
  uint seed[RF_SOBOL_PREPARED_SEEDS];
  uint dims[RF_SOBOL_PREPARED_SEEDS][RF_SOBOL_DIMS];
} RfSobolSeeds;
void sobol_prepare_seeds(RfSobolSeeds* out, uint camera_seed, uint light_seed);
/* The prepared seeds of `seed` for index block `hi` in `t`, or 0 where there are none. */
RF_FN const uint* sobol_prepared_seeds(const RfSobolSeeds* t, uint seed, uint hi) {
  if (!t || hi != 0u) return 0;
  for (int k = 0; k < RF_SOBOL_PREPARED_SEEDS; ++k)
    if (t->seed[k] == seed) return t->dims[k];
  return 0;
}
#endif

/* The sample of index `index` in dimension `dim`, in [0,1). */
RF_FN_HOT float sobol_sample(rf_u64 index, uint dim, uint seed) {
  uint lo = (uint)(index & 0xFFFFFFFFu);
  uint hi = (uint)(index >> 32);
  if (dim < RF_SOBOL_DIMS) {
    const uint scramble = sobol_seed(seed, dim, hi);
    return u32_to_unit_float(owen_scramble_reversed(sobol_bits_reversed(lo, dim), scramble));
  }
  return u32_to_unit_float(hash_combine(hash_combine(hash_combine(seed, dim), lo), hi));
}

#if !RF_DEVICE
/* Host: RF_SOBOL_BLOCK consecutive dimensions [dim, dim + RF_SOBOL_BLOCK) of index `lo` at
   once, bit for bit the values of sobol_sample() (the same integer steps on 8 lanes; the
   conversion to float is exact), given the dimensions' prepared scramble seeds. One path's
   bounce reads 7 dimensions; one at a time, their table lookups and scrambles were 14 % of
   the native device's path tracing (docs/devices.md, "Where the time goes"). Written with
   the compiler's vector types: the native device's file is compiled for the host's vector
   instructions (AVX2: one instruction per step), any other for baseline x86-64. */
#define RF_SOBOL_BLOCK 8u
typedef uint rf_u32x8 __attribute__((vector_size(32)));
typedef int rf_i32x8 __attribute__((vector_size(32)));
typedef float rf_f32x8 __attribute__((vector_size(32)));
RF_FN void sobol_block(uint lo, uint dim, const uint* scramble, float* out) {
  rf_u32x8 x, s, t;
  const uint* tab = rf_sobol_bytes + dim;
  __builtin_memcpy(&x, tab + (lo & 255u) * RF_SOBOL_DIMS, sizeof x);
  __builtin_memcpy(&t, tab + (256u + ((lo >> 8) & 255u)) * RF_SOBOL_DIMS, sizeof t);
  x ^= t;
  __builtin_memcpy(&t, tab + (512u + ((lo >> 16) & 255u)) * RF_SOBOL_DIMS, sizeof t);
  x ^= t;
  __builtin_memcpy(&t, tab + (768u + (lo >> 24)) * RF_SOBOL_DIMS, sizeof t);
  x ^= t;
  __builtin_memcpy(&s, scramble + dim, sizeof s);
  /* laine_karras_permutation, then reverse_bits_u32 */
  x += s;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  x = (x >> 16) | (x << 16);
  /* u32_to_unit_float: the top 24 bits, below 2^24, so the signed conversion is exact */
  rf_f32x8 f = __builtin_convertvector((rf_i32x8)(x >> 8), rf_f32x8) * (1.0f / 16777216.0f);
  __builtin_memcpy(out, &f, sizeof f);
}
#define RF_SAMPLER_NO_BLOCK 0x80000000u /* dim - RF_SAMPLER_NO_BLOCK is never below the block */
#endif

/* A sampler is a sample index plus the next dimension to consume, or (pss != 0) a vector of
   primary samples that a Markov chain owns (rf_mlt.h): the same path code reads either. On the
   host it keeps the last block of dimensions it computed (sobol_block). */
typedef struct {
  rf_u64 index;
  uint dim;
  uint seed;
  RF_GLOBAL const float* pss;
#if !RF_DEVICE
  const RfSobolSeeds* prepared; /* the render's prepared scramble seeds, or 0 */
  uint block_dim;               /* the first dimension in block[], or RF_SAMPLER_NO_BLOCK */
  float block[RF_SOBOL_BLOCK];
#endif
} RfSampler;

RF_FN RfSampler sampler_make(rf_u64 index, uint seed, uint first_dim) {
  RfSampler s;
  s.index = index;
  s.dim = first_dim;
  s.seed = seed;
  s.pss = 0;
#if !RF_DEVICE
  s.prepared = 0;
  s.block_dim = RF_SAMPLER_NO_BLOCK;
#endif
  return s;
}
/* A sampler over a primary-sample vector: dimension d reads pss[d]. */
RF_FN RfSampler sampler_make_pss(RF_GLOBAL const float* pss, uint first_dim) {
  RfSampler s = sampler_make(0u, 0u, first_dim);
  s.pss = pss;
  return s;
}
#if !RF_DEVICE
/* Host: computes the sampler's block from dimension dim where the table and the prepared seeds
   cover it; 0 where they do not (the values are then computed one at a time). */
RF_FN int sampler_fill_block(RfSampler* s, uint dim) {
  if (dim + RF_SOBOL_BLOCK > RF_SOBOL_DIMS) return 0;
  const uint* prepared = sobol_prepared_seeds(s->prepared, s->seed, (uint)(s->index >> 32));
  if (!prepared) return 0;
  sobol_block((uint)s->index, dim, prepared, s->block);
  s->block_dim = dim;
  return 1;
}
#endif
RF_FN_HOT float sampler_get(RfSampler* s, uint dim) {
  if (s->pss) return s->pss[dim];
#if !RF_DEVICE
  /* a dimension in the block, or the block starting at it; else one value as the devices
     compute it */
  const uint k = dim - s->block_dim;
  if (k < RF_SOBOL_BLOCK) return s->block[k];
  if (sampler_fill_block(s, dim)) return s->block[0];
  if (dim < RF_SOBOL_DIMS) {  /* the last dimensions of the table, past a whole block */
    const uint* prepared = sobol_prepared_seeds(s->prepared, s->seed, (uint)(s->index >> 32));
    if (prepared)
      return u32_to_unit_float(owen_scramble_reversed(sobol_bits_reversed((uint)s->index, dim), prepared[dim]));
  }
#endif
  return sobol_sample(s->index, dim, s->seed);
}
/* A path vertex is about to read dimensions [dim, dim + count), in an order of its own: the
   host computes their block now, unless it holds them already (the block that a first read
   past dim would start would miss dim itself). The devices read each value when asked. */
RF_FN void sampler_expect(RfSampler* s, uint dim, uint count) {
#if !RF_DEVICE
  const uint k = dim - s->block_dim;
  if (s->pss || (k < RF_SOBOL_BLOCK && k + count <= RF_SOBOL_BLOCK)) return;
  sampler_fill_block(s, dim);
#else
  (void)s, (void)dim, (void)count;
#endif
}
RF_FN_HOT float sampler_next(RfSampler* s) {
  float v = sampler_get(s, s->dim);
  s->dim += 1u;
  return v;
}

/* Image-plane position of the sample `smp` (its index and seed) over the whole image (docs/design.md
   M1, M2), in pixels: dimensions 0-1. random != 0 selects the pseudo-random baseline
   (--image-sampler random). A camera path reads them through its own sampler (on the host,
   the block that holds its first dimensions). */
RF_FN_HOT float2 image_position_of(RfSampler* smp, int random, int width, int height) {
  float u, v;
  if (random) {
    const rf_u64 index = smp->index;
    uint h =
        hash_combine(hash_combine(hash_u32(smp->seed ^ 0x5bd1e995u), (uint)(index & 0xFFFFFFFFu)), (uint)(index >> 32));
    u = u32_to_unit_float(h);
    v = u32_to_unit_float(hash_u32(h ^ 0x68e31da4u));
  } else {
    u = sampler_get(smp, 0u);
    v = sampler_get(smp, 1u);
  }
  return make_float2(u * (float)width, v * (float)height);
}
RF_FN float2 image_position(rf_u64 index, uint seed, int random, int width, int height) {
  RfSampler smp = sampler_make(index, seed, 0u);
  return image_position_of(&smp, random, width, height);
}

/* The pixel a film position lands in. Float rounding of u * width can reach width itself for
   wide images, so the index is clamped. */
RF_FN uint image_pixel(float pos, int size) {
  uint p = (uint)pos;
  return p < (uint)size ? p : (uint)(size - 1);
}

#endif
