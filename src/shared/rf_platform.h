/* rf_platform.h: the shim that lets one C source compile as OpenCL C 1.2 and as host C++.
 *
 * Every header in src/shared/ is written in the common subset: functions are RF_FN, buffers
 * are RF_GLOBAL pointers, vectors are float2/float3/float4 with member access only (no
 * swizzles, no OpenCL vector literals: use make_float3()). On the host this file supplies
 * those vector types with the operators OpenCL C has built in, so host unit tests call
 * exactly the functions the kernels call.
 *
 * Never put float3 in a struct that crosses the host/device boundary: OpenCL's float3 is
 * 16 bytes, the host's is 12. Use float4 (both 16-byte aligned) or scalars.
 */
#ifndef RF_PLATFORM_H
#define RF_PLATFORM_H

#ifdef __OPENCL_VERSION__
/* ---------------------------------------------------------------- OpenCL C side */
#define RF_DEVICE 1
#define RF_FN static inline
#define RF_FN_HOT static inline
/* a function kept out of line in kernels (a rarely taken, long path that would crowd the hot
   one); inline on the host */
#define RF_NOINLINE static __attribute__((noinline))
#define RF_GLOBAL __global
#define RF_CONSTANT __constant
#define RF_CONSTANT_TABLE __constant
#define RF_CONSTANT_TABLE_PTR __constant
typedef ulong rf_u64;
typedef long rf_i64;

RF_FN float2 make_float2(float x, float y) { return (float2)(x, y); }
RF_FN float3 make_float3(float x, float y, float z) { return (float3)(x, y, z); }
RF_FN float4 make_float4(float x, float y, float z, float w) { return (float4)(x, y, z, w); }
RF_FN float3 f4_xyz(float4 v) { return (float3)(v.x, v.y, v.z); }
/* sin and cos of one angle; the device's native versions suffice for sampling directions */
RF_FN float sincos_f(float x, float* c) {
  *c = native_cos(x);
  return native_sin(x);
}
RF_FN float4 f3_to_f4(float3 v, float w) { return (float4)(v.x, v.y, v.z, w); }

#else
/* ---------------------------------------------------------------- host C++ side */
#include <cmath>
#include <cstdint>
#include <cstring>

#define RF_DEVICE 0
#define RF_FN static inline
/* A function on a hot path that the host compiler must inline: a small one so that its latency
   chain overlaps the caller's work, a stage's helper (bsdf_sample, light_sample) so that the
   native device's specialized stages fold their constants into it (docs/devices.md, "The native
   device"); OpenCL compilers inline everything anyway. */
#define RF_FN_HOT static inline __attribute__((always_inline))
#define RF_NOINLINE static inline
#define RF_GLOBAL
#define RF_CONSTANT
#define RF_CONSTANT_TABLE static const
#define RF_CONSTANT_TABLE_PTR const
typedef unsigned int uint;
typedef uint64_t rf_u64;
typedef int64_t rf_i64;

using std::acos;
using std::atan2;
using std::exp;
using std::fabs;
using std::floor;
using std::fmax;
using std::fmin;
using std::log;
using std::sqrt;

/* Zero by default, so that host-side descriptions (scene.h) start out defined. */
struct float2 {
  float x = 0, y = 0;
};
struct float3 {
  float x = 0, y = 0, z = 0;
};
struct alignas(16) float4 {
  float x, y, z, w;
};
static_assert(sizeof(float4) == 16 && alignof(float4) == 16, "float4 must match OpenCL");

inline float2 make_float2(float x, float y) { return float2{x, y}; }
inline float3 make_float3(float x, float y, float z) { return float3{x, y, z}; }
inline float4 make_float4(float x, float y, float z, float w) { return float4{x, y, z, w}; }
inline float3 f4_xyz(float4 v) { return float3{v.x, v.y, v.z}; }
inline float4 f3_to_f4(float3 v, float w) { return float4{v.x, v.y, v.z, w}; }
inline float sincos_f(float x, float* c) {
  *c = std::cos(x);
  return std::sin(x);
}

inline float3 operator+(float3 a, float3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline float3 operator-(float3 a, float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline float3 operator*(float3 a, float3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline float3 operator/(float3 a, float3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
inline float3 operator*(float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator*(float s, float3 a) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator/(float3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
inline float3 operator-(float3 a) { return {-a.x, -a.y, -a.z}; }
inline float3& operator+=(float3& a, float3 b) { return a = a + b; }
inline float3& operator*=(float3& a, float3 b) { return a = a * b; }
inline float3& operator*=(float3& a, float s) { return a = a * s; }

inline float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float3 cross(float3 a, float3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(float3 a) { return std::sqrt(dot(a, a)); }
inline float3 normalize(float3 a) { return a * (1.0f / length(a)); }
inline float3 fmin(float3 a, float3 b) { return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)}; }
inline float3 fmax(float3 a, float3 b) { return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)}; }
inline float clamp(float x, float lo, float hi) { return std::fmin(std::fmax(x, lo), hi); }
inline float mix(float a, float b, float t) { return a + (b - a) * t; }

inline uint as_uint(float f) {
  uint u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float as_float(uint u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline int as_int(float f) {
  int i;
  std::memcpy(&i, &f, 4);
  return i;
}
inline float as_float(int i) {
  float f;
  std::memcpy(&f, &i, 4);
  return f;
}
inline int isfinite_f(float f) { return std::isfinite(f) ? 1 : 0; }
#endif

#ifdef __OPENCL_VERSION__
RF_FN int isfinite_f(float f) { return isfinite(f) ? 1 : 0; }
#endif

/* RF_CHECK(cond): an invariant the code assumes where it crosses a boundary (a launch's sizes,
   a light's type, a pipeline slot). In debug and sanitizer builds (RF_CHECKS, set by CMake) a
   false one prints "rayfilm: check failed: FILE:LINE: cond" and aborts; in release builds, and
   on the OpenCL devices, it costs nothing. Bad input is never left to a check: it is refused
   with a message before. */
#if !defined(__OPENCL_VERSION__) && defined(RF_CHECKS) && RF_CHECKS
void rf_check_failed(const char* file, int line, const char* cond);
#define RF_CHECK(cond) ((cond) ? (void)0 : rf_check_failed(__FILE__, __LINE__, #cond))
#else
#define RF_CHECK(cond) ((void)0)
#endif

/* min/max without IEEE NaN rules: one instruction on every target, where fmin/fmax are
   several (or a libm call on the host). For hot paths whose inputs are never NaN, or where a
   NaN may fall either way (the slab test). */
RF_FN float minf(float a, float b) { return a < b ? a : b; }
RF_FN float maxf(float a, float b) { return a > b ? a : b; }

#define RF_PI 3.14159265358979323846f
#define RF_INV_PI 0.31830988618379067154f
#define RF_INF 3.0e38f
#define RF_ONE_MINUS_EPSILON 0.99999994f /* the largest float below 1 */

#endif
