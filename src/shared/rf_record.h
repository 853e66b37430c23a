/* rf_record.h: the sample record, the only contract between the device and the film
 * (docs/design.md M8): float4, .xyz = linear RGB contribution, .w = the pixel as two 16-bit integers
 * (x in the low half, y in the high half) whose 32 bits are reinterpreted as a float.
 * The largest image is therefore 65535 x 65535 (x, y <= 65534), and the coordinate pair
 * (65535, 65535) is free to mark an empty slot (a path that contributed nothing).
 * The .w bits are only ever copied, never used in float arithmetic.
 */
#ifndef RF_RECORD_H
#define RF_RECORD_H
#include "rf_platform.h"

#define RF_RECORD_EMPTY_BITS 0xFFFFFFFFu
#define RF_MAX_IMAGE_DIM 65535

RF_FN uint record_pack_pixel(uint x, uint y) { return (x & 0xFFFFu) | ((y & 0xFFFFu) << 16); }
RF_FN uint record_pixel_x(uint bits) { return bits & 0xFFFFu; }
RF_FN uint record_pixel_y(uint bits) { return bits >> 16; }

RF_FN float4 record_make(float3 rgb, uint x, uint y) {
  return make_float4(rgb.x, rgb.y, rgb.z, as_float(record_pack_pixel(x, y)));
}
RF_FN float4 record_empty(void) { return make_float4(0.0f, 0.0f, 0.0f, as_float(RF_RECORD_EMPTY_BITS)); }
RF_FN uint record_bits(float4 r) { return as_uint(r.w); }
/* A non-empty record that a device film may add: its pixel inside a width x height image and
   its color finite (the host film counts the two failures apart, film/film.cpp). */
RF_FN int record_addable(float4 r, int width, int height) {
  uint bits = record_bits(r);
  return record_pixel_x(bits) < (uint)width && record_pixel_y(bits) < (uint)height && isfinite_f(r.x) &&
         isfinite_f(r.y) && isfinite_f(r.z);
}

#endif
