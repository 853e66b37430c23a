/* rf_scene_view.h: the device-side view of a compiled scene: the buffers a kernel receives,
   gathered into one private struct so that shared functions take a single argument. */
#ifndef RF_SCENE_VIEW_H
#define RF_SCENE_VIEW_H
#include "rf_sobol.h"
#include "rf_types.h"

typedef struct {
  RF_GLOBAL const RfBvhNode* nodes;
  RF_GLOBAL const RfTriangle* tris;
  RF_GLOBAL const RfTriNormals* normals;
  RF_GLOBAL const RfMaterial* materials;
  RF_GLOBAL const RfLight* lights;
  RF_GLOBAL const RfTriUV* uvs; /* per triangle */
  RF_GLOBAL const RfTexture* textures;
  RF_GLOBAL const float* data; /* texels, environment distributions, material tables */
  int num_lights;
  float epsilon;
  int env_light; /* index of the environment emitter in `lights`, -1: none */
#if !RF_DEVICE
  /* the native device's ray engine (Embree, src/device/embree_scene.h); null: the BVH above */
  const struct RfRayEngine* engine;
  /* the render's prepared Sobol scramble seeds (rf_sobol.h); null: computed as the devices do */
  const RfSobolSeeds* sobol;
#endif
} RfSceneView;

/* The sampler of sample `index` (sampler_make), with the render's prepared seeds on the host. */
RF_FN RfSampler scene_sampler(const RfSceneView* sc, rf_u64 index, uint seed, uint first_dim) {
  RfSampler s = sampler_make(index, seed, first_dim);
#if !RF_DEVICE
  s.prepared = sc->sobol;
#else
  (void)sc;
#endif
  return s;
}

RF_FN int tri_material(RfTriangle t) { return as_int(t.v0.w); }
RF_FN int tri_light(RfTriangle t) { return as_int(t.e1.w); }

/* Texture coordinates at barycentrics (b1, b2) of triangle `tri`. */
RF_FN float2 tri_uv(const RfSceneView* sc, int tri, float b1, float b2) {
  RfTriUV tu = sc->uvs[tri];
  return make_float2(tu.uv01.x + (tu.uv01.z - tu.uv01.x) * b1 + (tu.uv2.x - tu.uv01.x) * b2,
                     tu.uv01.y + (tu.uv01.w - tu.uv01.y) * b1 + (tu.uv2.y - tu.uv01.y) * b2);
}

#endif
