// layout_check.cpp: compile-time checks that the structs crossing the device boundary have
// the layout OpenCL C gives them (tests/test_device.cpp asks the device for the same).
#include <cstddef>

#include "shared/rf_types.h"

static_assert(sizeof(RfBvhNode) == 32 && offsetof(RfBvhNode, offset) == 12 && offsetof(RfBvhNode, count) == 28);
static_assert(sizeof(RfTriangle) == 48 && offsetof(RfTriangle, e2) == 32);
static_assert(sizeof(RfTriNormals) == 48);
static_assert(sizeof(RfMaterial) == 224 && offsetof(RfMaterial, map) == 124 &&
              offsetof(RfMaterial, blend_texture) == 204 && offsetof(RfMaterial, blend_weight) == 216 &&
              offsetof(RfMaterial, map_texture) == 192 && offsetof(RfMaterial, lobes) == 128 &&
              offsetof(RfMaterial, lobe_textures) == 160 && offsetof(RfMaterial, flags) == 104 &&
              offsetof(RfMaterial, opacity_texture) == 112 && offsetof(RfMaterial, spec) == 48 &&
              offsetof(RfMaterial, type) == 64 && offsetof(RfMaterial, ior) == 68 &&
              offsetof(RfMaterial, two_sided) == 72 && offsetof(RfMaterial, texture) == 88 &&
              offsetof(RfMaterial, nonlinear) == 100);
static_assert(sizeof(RfLight) == 160 && offsetof(RfLight, tri) == 112 && offsetof(RfLight, cdf) == 124 &&
              offsetof(RfLight, env_height) == 140 && offsetof(RfLight, type) == 144);
static_assert(sizeof(RfLightPath) == 96 && offsetof(RfLightPath, index) == 64 &&
              offsetof(RfLightPath, light_flags) == 80);
static_assert(sizeof(RfTexture) == 96 && offsetof(RfTexture, type) == 64 && offsetof(RfTexture, bilinear) == 84);
static_assert(sizeof(RfTriUV) == 32);
static_assert(sizeof(RfCamera) == 128 && offsetof(RfCamera, tan_x) == 64 && offsetof(RfCamera, height) == 76 &&
              offsetof(RfCamera, filter) == 96 && offsetof(RfCamera, sample_border) == 112 &&
              offsetof(RfCamera, shift_x) == 116);
static_assert(sizeof(RfBatchParams) == 64 && offsetof(RfBatchParams, bounce) == 52 && offsetof(RfBatchParams, count) == 8 &&
              offsetof(RfBatchParams, scene_epsilon) == 36);
static_assert(sizeof(RfChainParams) == 312 && offsetof(RfChainParams, chains) == 16 &&
              offsetof(RfChainParams, b) == 40 && offsetof(RfChainParams, large_density) == 180);
