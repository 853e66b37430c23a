/* rf_types.h: every struct that crosses the host/device boundary, defined once.
 *
 * Layout rules: 16-byte vectors are float4; scalars are 4 bytes; no float3; explicit padding
 * so that OpenCL C and the host agree. src/device/layout_check.cpp static_asserts the sizes
 * and offsets on the host, and tests/test_device_parity.cpp asks the device for the same.
 */
#ifndef RF_TYPES_H
#define RF_TYPES_H
#include "rf_platform.h"

/* BVH node, 32 bytes. Leaf: count > 0 primitives from `offset`. Interior: count = -(axis+1),
   the first child follows the node, the second child is at `offset`. */
typedef struct {
  float bmin[3];
  int offset;
  float bmax[3];
  int count;
} RfBvhNode;

/* A triangle as Moller-Trumbore wants it: v0 and the edges. v0.w = material index,
   e1.w = emitter index or -1, e2.w = unused (all as int bits). */
typedef struct {
  float4 v0;
  float4 e1;
  float4 e2;
} RfTriangle;

/* Shading normals at the three vertices (.w unused). */
typedef struct {
  float4 n0;
  float4 n1;
  float4 n2;
} RfTriNormals;

#define RF_MAT_DIFFUSE 0
#define RF_MAT_MIRROR 1
#define RF_MAT_GLASS 2
#define RF_MAT_ROUGH_CONDUCTOR 3

typedef struct {
  float4 albedo; /* diffuse reflectance, or specular reflectance/transmittance */
  int type;      /* RF_MAT_* */
  float ior;     /* interior / exterior index of refraction (glass) */
  int two_sided; /* 0: black seen from the back, as Mitsuba's BSDFs without `twosided` */
  float alpha;   /* GGX roughness (rough conductor) */
  float4 eta;    /* conductor: real part of the complex index of refraction, per channel */
  float4 k;      /* conductor: imaginary part (absorption), per channel */
} RfMaterial;

/* An emitter, chosen by power: an emitting triangle with uniform radiance on its front side
   (tri >= 0), a point or spot light at `position` (tri = -1, radiance holds the intensity; a
   point light is a spot light whose cone is the whole sphere), or a directional light
   (tri = -2: position.xyz is the direction of travel, radiance the irradiance, spot_axis the
   scene's bounding sphere). */
typedef struct {
  float4 radiance;
  float4 position;
  float4 spot_axis; /* xyz: beam axis; w: cos of the cutoff angle (-1: a point light) */
  float4 spot_beam; /* x: cos of the beam width; y: cutoff angle; z: 1 / (cutoff - beam width) */
  int tri;
  float area;
  float pdf_select; /* probability of choosing this emitter */
  float cdf;        /* inclusive cumulative selection probability */
} RfLight;

/* Pinhole or thin-lens camera. A film position (x, y) in pixels maps to the pinhole direction
   w + (2x/W - 1) * tan_x * u + (1 - 2y/H) * tan_y * v. */
typedef struct {
  float4 pos;
  float4 u;
  float4 v;
  float4 w;
  float tan_x;
  float tan_y;
  int width;
  int height;
  float lens_radius;    /* thin lens aperture radius; 0: a pinhole */
  float focus_distance; /* thin lens: distance of the plane in focus, along w */
  int pad0;
  int pad1;
} RfCamera;

/* Per-batch parameters of the camera-sample kernels. */
typedef struct {
  rf_u64 index_base; /* global index of the batch's first sample */
  uint count;        /* samples in the batch */
  uint seed;
  int max_depth;    /* maximum number of path segments (Mitsuba's max_depth) */
  int rr_depth;     /* Russian roulette from this depth on; >= max_depth disables it */
  int random_image; /* 1: pseudo-random image positions (baseline) */
  int sorted;       /* 1: camera samples are in Morton order via the order buffer */
  int num_lights;
  float scene_epsilon; /* ray offset scale */
  int mis;             /* 1: IBPT, weight each strategy against all three (docs/estimators.md) */
  int pad1;
} RfBatchParams;

/* The state of a light path between bounce kernels (light tracing and IBPT's light pass).
   The ray to trace next leaves vertex y_n (n = depth). */
typedef struct {
  float4 o;    /* xyz: origin of the next ray; w: solid-angle pdf (or delta lobe probability) of its direction */
  float4 d;    /* xyz: its direction; w: |cos| of that direction at y_n's geometric normal */
  float4 beta; /* xyz: throughput; w: MIS running ratio A_n (docs/estimators.md, "IBPT") */
  float4 mis;  /* x: r(y_1); y: area pdf of light sampling at y_0; z: 1 if y_1 is specular; w: 1 point/spot, 2 directional */
  rf_u64 index;
  int depth;
  int alive;
} RfLightPath;

#endif
