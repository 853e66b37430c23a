/* rf_morton.h: 2-D Morton (Z-order) codes of pixel coordinates (docs/design.md M7). */
#ifndef RF_MORTON_H
#define RF_MORTON_H
#include "rf_platform.h"

/* Spreads the low 16 bits of x to the even bit positions. */
RF_FN uint morton_part1by1(uint x) {
  x &= 0x0000FFFFu;
  x = (x | (x << 8)) & 0x00FF00FFu;
  x = (x | (x << 4)) & 0x0F0F0F0Fu;
  x = (x | (x << 2)) & 0x33333333u;
  x = (x | (x << 1)) & 0x55555555u;
  return x;
}
RF_FN uint morton_compact1by1(uint x) {
  x &= 0x55555555u;
  x = (x | (x >> 1)) & 0x33333333u;
  x = (x | (x >> 2)) & 0x0F0F0F0Fu;
  x = (x | (x >> 4)) & 0x00FF00FFu;
  x = (x | (x >> 8)) & 0x0000FFFFu;
  return x;
}
RF_FN uint morton_encode(uint x, uint y) { return morton_part1by1(x) | (morton_part1by1(y) << 1); }
RF_FN uint morton_decode_x(uint code) { return morton_compact1by1(code); }
RF_FN uint morton_decode_y(uint code) { return morton_compact1by1(code >> 1); }

#endif
