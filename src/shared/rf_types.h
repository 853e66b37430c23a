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

/* Material types: one per BSDF header (rf_bsdf_*.h), dispatched by rf_bsdf.h. */
#define RF_MAT_NONE -1 /* absorbs everything (the back of a masked one-sided surface) */
#define RF_MAT_DIFFUSE 0
#define RF_MAT_MIRROR 1 /* smooth conductor (Fresnel from eta, k; eta 0, k 1: an ideal mirror) */
#define RF_MAT_GLASS 2  /* smooth dielectric */
#define RF_MAT_ROUGH_CONDUCTOR 3
#define RF_MAT_ROUGH_DIELECTRIC 4
#define RF_MAT_THIN_DIELECTRIC 5
#define RF_MAT_PLASTIC 6
#define RF_MAT_ROUGH_PLASTIC 7
#define RF_MAT_PRINCIPLED 8 /* Mitsuba's `principled` (rf_bsdf_principled.h) */
#define RF_MAT_BLEND 9      /* Mitsuba's `blendbsdf`: one of two materials, chosen per vertex (material_at) */
#define RF_MAT_TWO_FACED 10 /* Mitsuba's `twosided` of two BSDFs: one material on the front, one on the back */
#define RF_MAT_PRINCIPLED_THIN 11 /* Mitsuba's `principledthin` (rf_bsdf_principled_thin.h) */
#define RF_MAX_BLEND_DEPTH 8 /* blends and two-faced materials inside each other: the loader refuses deeper nests */

/* Material flags (RfMaterial.flags), computed once on the host by bsdf_flags(). */
#define RF_BSDF_SMOOTH 1u       /* a non-delta lobe: next-event estimation and connections use it */
#define RF_BSDF_DELTA 2u        /* a delta lobe, reached only by sampling */
#define RF_BSDF_TRANSMISSION 4u /* a non-delta lobe crosses the surface: lights and the camera behind connect */
#define RF_BSDF_TWO_SIDED 8u    /* scatters seen from either side (else the back absorbs, as in Mitsuba) */
#define RF_BSDF_ORIENTED 16u    /* knows inside from outside: its frame keeps the mesh's front side */
#define RF_BSDF_NULL 32u        /* an opacity mask: a pass-through delta lobe of probability 1 - opacity */
#define RF_BSDF_NEEDS_UV 64u    /* reads texture coordinates (a texture, or an anisotropic tangent frame) */
#define RF_BSDF_MAPPED 128u     /* a bump or normal map perturbs its shading frame (rf_bump.h) */

/* Shading-frame perturbations (RfMaterial.map): Mitsuba's bumpmap and normalmap wrappers. */
#define RF_MAP_NONE 0
#define RF_MAP_BUMP 1           /* heights: a scalar texture (its luminance) times map_scale */
#define RF_MAP_NORMAL 2         /* tangent-space normals: an RGB texture, n = 2 rgb - 1 */
#define RF_MAPF_MIRRORED 1u     /* the map is inside `twosided`, which mirrors it on the back */
#define RF_MAPF_KEEP_INVALID 2u /* Mitsuba's flip_invalid_normals = false */
#define RF_MAPF_NO_SHADOWING 4u /* Mitsuba's use_shadowing_function = false */

#define RF_DIST_GGX 0
#define RF_DIST_BECKMANN 1

typedef struct {
  float4 albedo;       /* diffuse reflectance (diffuse, plastics), or specular reflectance */
  float4 eta;          /* conductor: real part of the complex index of refraction, per channel */
  float4 k;            /* conductor: imaginary part (absorption), per channel; principled: (x)
                          its anisotropic, for alphas recomputed from a roughness texture */
  float4 spec;         /* dielectrics: specular transmittance; plastics: specular reflectance
                          (w: the probability of sampling the specular lobe at normal incidence);
                          principled: the sampling rates of its diffuse, specular and clearcoat
                          lobes, and (w) its roughness */
  int type;            /* RF_MAT_* */
  float ior;           /* interior / exterior index of refraction (dielectrics, plastics) */
  int two_sided;       /* 0: black seen from the back, as Mitsuba's BSDFs without `twosided` */
  float alpha_u;       /* microfacet roughness along the tangent (rough materials) */
  float alpha_v;       /* and along the bitangent (alpha_u for an isotropic surface) */
  int distribution;    /* RF_DIST_* */
  int texture;         /* texture of `albedo` (RfTexture index), -1: constant */
  int table;           /* rough plastic: offset in the scene's float data of its transmittance table */
  float fdr_int;       /* plastics: diffuse reflectance of the interface seen from inside */
  int nonlinear;       /* plastics: Mitsuba's `nonlinear` (internal scattering tints the color) */
  uint flags;          /* RF_BSDF_*, from bsdf_flags() */
  float opacity;       /* opacity mask: probability of scattering (1: opaque) */
  int opacity_texture; /* texture of `opacity` (its luminance), -1: constant */
  int roughness_texture;   /* principled: textures of roughness and anisotropic (their luminance), */
  int anisotropic_texture; /* -1: constant */
  int map;                 /* RF_MAP_*: a bump or normal map around the BSDF (rf_bump.h) */
  float4 lobes;            /* principled: metallic, spec_trans, spec_tint, sheen */
  float4 lobes2;           /* principled: sheen_tint, clearcoat, clearcoat_gloss, flatness */
  int lobe_textures[8];    /* principled: textures of lobes and lobes2, in that order, -1: constant */
  int map_texture;         /* the map's texture (RfTexture index) */
  float map_scale;         /* bump: the heights' scale */
  uint map_flags;          /* RF_MAPF_* (rf_bump.h) */
  int blend_texture;       /* blend: texture of the weight (its luminance), -1: constant */
  int blend0;              /* blend: the materials (indices) of weight 0 and weight 1; two-faced: */
  int blend1;              /* the front's and the back's */
  float blend_weight; /* blend: the constant weight, the probability of blend1 */
  int pad0;
} RfMaterial;

/* A texture: an image in the scene's float data (RGB per texel, row 0 at v = 0 after
   Mitsuba's flip) or a procedural checkerboard; uv are transformed by the 2x3 matrix first. */
#define RF_TEX_BITMAP 0
#define RF_TEX_CHECKER 1
#define RF_WRAP_REPEAT 0
#define RF_WRAP_MIRROR 1
#define RF_WRAP_CLAMP 2
typedef struct {
  float4 uv_row0; /* u' = dot(xyz, (u, v, 1)) */
  float4 uv_row1; /* v' = dot(xyz, (u, v, 1)) */
  float4 color0;  /* checkerboard colors */
  float4 color1;
  int type;   /* RF_TEX_* */
  int offset; /* bitmap: first float of the texels */
  int width;
  int height;
  int wrap;     /* RF_WRAP_* */
  int bilinear; /* 0: nearest */
  int pad0, pad1;
} RfTexture;

/* Triangle texture coordinates: (u0, v0, u1, v1), (u2, v2, -, -). */
typedef struct {
  float4 uv01;
  float4 uv2;
} RfTriUV;

/* An emitter, chosen by power, of one of these types: an emitting triangle `tri` with radiance
   on its front side (uniform, or `radiance` times a texture at the triangle's uv), a point or
   spot light at `position` (radiance holds the intensity; a point light is a spot light whose
   cone is the whole sphere), a directional light (position.xyz is the direction of travel,
   radiance the irradiance), or the environment (constant radiance, or an importance-sampled
   map, see rf_env.h). For the last two spot_axis holds the scene's bounding sphere; tri is -1
   for all but area lights. What a type is, the integrators ask of light_flags() (rf_light.h). */
#define RF_LIGHT_AREA 0
#define RF_LIGHT_POINT 1
#define RF_LIGHT_DIRECTIONAL 2
#define RF_LIGHT_ENV 3
/* light_flags(): a position no ray can hit (point, spot), a direction of travel no ray can
   meet (directional), at infinity (directional, environment: light paths start on the scene's
   disk), radiance from a texture. */
#define RF_LIGHT_DELTA_POSITION 1u
#define RF_LIGHT_DELTA_DIRECTION 2u
#define RF_LIGHT_INFINITE 4u
#define RF_LIGHT_TEXTURED 8u
typedef struct {
  float4 radiance;
  float4 position;
  float4 spot_axis; /* xyz: beam axis; w: cos of the cutoff angle (-1: a point light) */
  float4 spot_beam; /* x: cos of the beam width; y: cutoff angle; z: 1 / (cutoff - beam width) */
  float4 env_row0;  /* environment: rows of the world-to-map rotation */
  float4 env_row1;
  float4 env_row2;
  int tri;
  float area;
  float pdf_select; /* probability of choosing this emitter */
  float cdf;        /* inclusive cumulative selection probability */
  int texture;      /* textured radiance (an environment map, or an area emitter's): its RfTexture, -1: uniform */
  int env_dist;     /* offset in the float data of the map's sampling distribution */
  int env_width;    /* the distribution's columns and rows */
  int env_height;
  int type; /* RF_LIGHT_* */
  int pad[3];
} RfLight;

/* Pinhole or thin-lens camera, with its clip planes and the film's reconstruction filter
   (rf_filter.h). A film position (x, y) in pixels maps to the pinhole direction
   w + ((2x/W - 1) * tan_x + shift_x) * u + ((1 - 2y/H) * tan_y + shift_y) * v: the image is the
   window of half-sides tan_x, tan_y centred at (shift_x, shift_y) on the plane at distance 1. */
#define RF_FILTER_BOX 0
#define RF_FILTER_TENT 1
#define RF_FILTER_GAUSSIAN 2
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
  float near_clip;      /* camera rays see what lies between these depths along w */
  float far_clip;
  int filter;          /* RF_FILTER_* */
  float filter_radius; /* pixels */
  float filter_alpha;  /* gaussian: -1 / (2 stddev^2) */
  float filter_bias;   /* gaussian: exp(alpha radius^2), subtracted so that it ends at zero */
  int sample_border;   /* 1: film positions within the filter's reach beyond the edge are sampled */
  float shift_x;       /* the image's centre on the plane at distance 1, along u and v: nonzero for a */
  float shift_y;       /* crop window or a principal point offset (docs/estimators.md, "Camera window") */
  int pad0;
} RfCamera;

/* The light pass raises flag (bounce % RF_ALIVE_SLOTS) of a small buffer while any of its
   paths is still alive after that bounce; the host ends a batch's bounces at a cleared one. */
#define RF_ALIVE_SLOTS 64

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
  int env_light;       /* index of the environment emitter, -1: none */
  int hide_emitters;   /* 1: the camera sees through area emitters and not the environment */
  int bounce;          /* light pass: the bounce this kernel computes (alive flag slot) */
  int pad0, pad1;
} RfBatchParams;

/* Per-pass parameters of the Markov chain kernels (rf_mlt.h, docs/estimators.md "MLT"). */
typedef struct {
  rf_u64 step;       /* the first step every chain takes in this pass, from 0 */
  rf_u64 index_base; /* bootstrap pass: the global index of its first item */
  uint chains;
  uint count;       /* work-items of this pass */
  uint dims;        /* primary samples per chain state (mlt_dims) */
  uint records;     /* records per state: 1 + max_depth (pssmlt) or 1 (mmlt) */
  int mmlt;         /* 1: each state has its own path length and strategy */
  float large_step; /* probability of a large step */
  float b;          /* the bootstrap estimate of the mean contribution of a state */
  uint steps;       /* steps every chain takes in this pass */
  /* Per path length k (MMLT; index 0 for PSSMLT), the step's record weights (equation MLT.3):
     weight = (1 - a, or a + large) scale[k] / (I + large_density[k]). */
  float scale[33];         /* C b_k / n_k: chains C, n_k of them at length k (PSSMLT: b) */
  float large_density[33]; /* large_step b_k (PSSMLT: large_step b) */
} RfChainParams;

/* The state of a light path between bounce kernels (light tracing and IBPT's light pass).
   The ray to trace next leaves vertex y_n (n = depth). */
typedef struct {
  float4 o;    /* xyz: origin of the next ray; w: solid-angle pdf (or delta lobe probability) of its direction */
  float4 d;    /* xyz: its direction; w: |cos| of that direction at y_n's geometric normal */
  float4 beta; /* xyz: throughput; w: MIS running ratio A_n (docs/estimators.md, "IBPT") */
  float4 mis;  /* x: r(y_1); y: area pdf of light sampling at y_0; z: 1 if y_1 is specular; w: unused */
  rf_u64 index;
  int depth;
  int alive;
  uint light_flags; /* light_flags() of the emitter y_0 */
} RfLightPath;

#endif
