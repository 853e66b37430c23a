/* rf_scene_args.cl: the arguments every pass's kernel starts with (device/backend.h, PassDecl;
   docs/devices.md): the scene's buffers, the camera, the batch's and the chains' parameters,
   the items' order, the record slot and the alive flags; then the state buffers it declares.
   And the view that gathers the scene. */
#ifndef RF_SCENE_ARGS_CL
#define RF_SCENE_ARGS_CL
#include "rf_scene_view.h"

#define RF_SCENE_ARGS                                                                                     \
  __global const RfBvhNode *nodes, __global const RfTriangle *tris, __global const RfTriNormals *normals, \
      __global const RfMaterial *materials, __global const RfLight *lights, __global const RfTriUV *uvs,  \
      __global const RfTexture *textures, __global const float *data

#define RF_PASS_ARGS                                                                                   \
  RF_SCENE_ARGS, RfCamera cam, RfBatchParams bp, RfChainParams cp, __global const uint *order, \
      __global float4 *records, __global uint *alive
#define RF_SCENE_VIEW(sc, bp)    \
  RfSceneView sc;                \
  sc.nodes = nodes;              \
  sc.tris = tris;                \
  sc.normals = normals;          \
  sc.materials = materials;      \
  sc.lights = lights;            \
  sc.uvs = uvs;                  \
  sc.textures = textures;        \
  sc.data = data;                \
  sc.num_lights = bp.num_lights; \
  sc.epsilon = bp.scene_epsilon; \
  sc.env_light = bp.env_light

#endif
