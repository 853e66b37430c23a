/* rf_math.h: small vector helpers and orthonormal frames shared by host and device. */
#ifndef RF_MATH_H
#define RF_MATH_H
#include "rf_platform.h"

RF_FN float3 f3_splat(float s) { return make_float3(s, s, s); }
RF_FN float f3_max_component(float3 v) { return maxf(v.x, maxf(v.y, v.z)); }
RF_FN int f3_is_zero(float3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }
RF_FN float luminance(float3 c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }
RF_FN float sqr(float x) { return x * x; }
/* OpenCL's normalize() and length() guard against overflow by rescaling, which PoCL pays for
   on every call; scene vectors are far from that range. */
RF_FN float f3_length(float3 v) { return sqrt(dot(v, v)); }
RF_FN float3 f3_normalize(float3 v) { return v * (1.0f / sqrt(dot(v, v))); }

/* An orthonormal basis around a unit normal: Duff et al., "Building an Orthonormal Basis,
   Revisited" (JCGT 2017), branchless. */
typedef struct {
  float3 s, t, n;
} RfFrame;

RF_FN RfFrame frame_from_normal(float3 n) {
  RfFrame f;
  float sign = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (sign + n.z);
  float b = n.x * n.y * a;
  f.s = make_float3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  f.t = make_float3(b, sign + n.y * n.y * a, -n.y);
  f.n = n;
  return f;
}
RF_FN float3 frame_to_local(RfFrame f, float3 v) { return make_float3(dot(v, f.s), dot(v, f.t), dot(v, f.n)); }
RF_FN float3 frame_to_world(RfFrame f, float3 v) { return f.s * v.x + f.t * v.y + f.n * v.z; }

#endif
