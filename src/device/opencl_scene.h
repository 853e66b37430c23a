// opencl_scene.h: a compiled scene uploaded to OpenCL buffers once per render.
#pragma once
#include "device/device.h"
#include "scene/scene.h"

namespace rf {

struct DeviceScene {
  Mem nodes, tris, normals, materials, lights, uvs, textures, data;
  int num_lights = 0;
  int env_light = -1;
  float epsilon = 0.0f;
  size_t bytes = 0;
  DeviceScene(DeviceContext& ctx, const CompiledScene& cs);
};

}  // namespace rf
