/* rf_sort.cl: camera-sample generation and the Morton-order radix sort (docs/design.md M7).
 *
 * The sort is a least-significant-digit radix sort on 4-bit digits over only the key bits
 * that the image size needs. It uses no atomics: the keys are split into `num_blocks`
 * contiguous blocks; one work-item counts (and later scatters) one block serially, which
 * keeps each pass stable. The digit-major histogram is scanned in one work-group.
 */
#include "rf_morton.h"
#include "rf_sobol.h"

#define RF_RADIX_BITS 4
#define RF_RADIX_BINS 16

/* keys[j] = Morton code of the pixel of sample base + j; vals[j] = j. */
__kernel void camera_sample_keys(ulong index_base, uint count, uint seed, int random_image, int width, int height,
                                 __global uint* keys, __global uint* vals) {
  uint j = get_global_id(0);
  if (j >= count) return;
  float2 pos = image_position(index_base + j, seed, random_image, width, height);
  keys[j] = morton_encode(image_pixel(pos.x, width), image_pixel(pos.y, height));
  vals[j] = j;
}

__kernel void radix_count(__global const uint* keys, uint count, uint block_size, uint num_blocks, uint shift,
                          __global uint* hist) {
  uint b = get_global_id(0);
  if (b >= num_blocks) return;
  uint c[RF_RADIX_BINS];
  for (int i = 0; i < RF_RADIX_BINS; ++i) c[i] = 0u;
  uint begin = b * block_size;
  uint end = min(begin + block_size, count);
  for (uint j = begin; j < end; ++j) c[(keys[j] >> shift) & (RF_RADIX_BINS - 1)] += 1u;
  for (int i = 0; i < RF_RADIX_BINS; ++i) hist[i * num_blocks + b] = c[i];
}

/* Exclusive scan of n values in one work-group of size `local_size` (a power of two):
   each work-item scans a contiguous chunk serially, the chunk totals are scanned in local
   memory (Hillis-Steele), then each chunk adds its offset. */
__kernel void radix_scan(__global uint* data, uint n, __local uint* partial) {
  uint lid = get_local_id(0);
  uint ls = get_local_size(0);
  uint chunk = (n + ls - 1u) / ls;
  uint begin = min(lid * chunk, n);
  uint end = min(begin + chunk, n);
  uint sum = 0u;
  for (uint i = begin; i < end; ++i) sum += data[i];
  partial[lid] = sum;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint off = 1u; off < ls; off <<= 1) {
    uint v = lid >= off ? partial[lid - off] : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    partial[lid] += v;
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  uint run = partial[lid] - sum; /* exclusive prefix of this chunk */
  for (uint i = begin; i < end; ++i) {
    uint v = data[i];
    data[i] = run;
    run += v;
  }
}

__kernel void radix_scatter(__global const uint* keys_in, __global const uint* vals_in, uint count, uint block_size,
                            uint num_blocks, uint shift, __global const uint* hist, __global uint* keys_out,
                            __global uint* vals_out) {
  uint b = get_global_id(0);
  if (b >= num_blocks) return;
  uint off[RF_RADIX_BINS];
  for (int i = 0; i < RF_RADIX_BINS; ++i) off[i] = hist[i * num_blocks + b];
  uint begin = b * block_size;
  uint end = min(begin + block_size, count);
  for (uint j = begin; j < end; ++j) {
    uint k = keys_in[j];
    uint dst = off[(k >> shift) & (RF_RADIX_BINS - 1)]++;
    keys_out[dst] = k;
    vals_out[dst] = vals_in[j];
  }
}
