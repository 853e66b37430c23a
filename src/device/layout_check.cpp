// layout_check.cpp: compile-time checks that the structs crossing the device boundary have
// the layout OpenCL C gives them (tests/test_device.cpp asks the device for the same).
#include <cstddef>

#include "shared/rf_types.h"

static_assert(sizeof(RfBvhNode) == 32 && offsetof(RfBvhNode, offset) == 12 && offsetof(RfBvhNode, count) == 28);
static_assert(sizeof(RfTriangle) == 48 && offsetof(RfTriangle, e2) == 32);
static_assert(sizeof(RfTriNormals) == 48);
static_assert(sizeof(RfMaterial) == 64 && offsetof(RfMaterial, alpha) == 28 && offsetof(RfMaterial, k) == 48 &&
              offsetof(RfMaterial, type) == 16 && offsetof(RfMaterial, ior) == 20 &&
              offsetof(RfMaterial, two_sided) == 24);
static_assert(sizeof(RfLight) == 80 && offsetof(RfLight, tri) == 64 && offsetof(RfLight, cdf) == 76);
static_assert(sizeof(RfCamera) == 96 && offsetof(RfCamera, tan_x) == 64 && offsetof(RfCamera, height) == 76);
static_assert(sizeof(RfBatchParams) == 48 && offsetof(RfBatchParams, count) == 8 &&
              offsetof(RfBatchParams, scene_epsilon) == 36);
