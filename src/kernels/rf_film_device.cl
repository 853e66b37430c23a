/* rf_film_device.cl: the device-side film baseline (docs/design.md section 7): records are added
   into an image in device memory with float adds emulated by 32-bit compare-exchange
   (OpenCL 1.2 has no float atomics). */
#include "rf_record.h"

inline void atomic_add_float(volatile __global float* p, float v) {
  volatile __global uint* u = (volatile __global uint*)p;
  uint old = *u;
  uint assumed;
  do {
    assumed = old;
    old = atomic_cmpxchg(u, assumed, as_uint(as_float(assumed) + v));
  } while (old != assumed);
}

__kernel void film_device_add(__global const float4* records, uint count, int width, int height, __global float* image,
                              __global uint* rejected) {
  uint j = get_global_id(0);
  if (j >= count) return;
  float4 r = records[j];
  uint bits = record_bits(r);
  if (bits == RF_RECORD_EMPTY_BITS) return;
  if (!record_addable(r, width, height)) {
    atomic_inc(rejected);
    return;
  }
  uint x = record_pixel_x(bits), y = record_pixel_y(bits);
  __global float* px = image + 4 * ((ulong)y * (ulong)width + x);
  atomic_add_float(px + 0, r.x);
  atomic_add_float(px + 1, r.y);
  atomic_add_float(px + 2, r.z);
}
