// device_scene.h: a compiled scene uploaded to device buffers once per render.
#pragma once
#include "device/device.h"
#include "scene/scene.h"

namespace rf {

struct DeviceScene {
  Mem nodes, tris, normals, materials, lights;
  int num_lights = 0;
  float epsilon = 0.0f;
  size_t bytes = 0;
  DeviceScene(DeviceContext& ctx, const CompiledScene& cs);
};

}  // namespace rf
