#include "device/opencl_scene.h"

namespace rf {

template <typename T>
static Mem upload(DeviceContext& ctx, const std::vector<T>& v, const char* what, size_t& bytes) {
  size_t n = v.size() * sizeof(T);
  bytes += n;
  if (v.empty()) return ctx.create_buffer(16, CL_MEM_READ_ONLY, nullptr, what);
  return ctx.create_buffer(n, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.data(), what);
}

DeviceScene::DeviceScene(DeviceContext& ctx, const CompiledScene& cs) {
  nodes = upload(ctx, cs.nodes, "bvh nodes", bytes);
  tris = upload(ctx, cs.tris, "triangles", bytes);
  normals = upload(ctx, cs.normals, "normals", bytes);
  materials = upload(ctx, cs.materials, "materials", bytes);
  lights = upload(ctx, cs.lights, "lights", bytes);
  uvs = upload(ctx, cs.uvs, "texture coordinates", bytes);
  textures = upload(ctx, cs.textures, "textures", bytes);
  data = upload(ctx, cs.data, "texels and tables", bytes);
  num_lights = static_cast<int>(cs.lights.size());
  env_light = cs.env_light;
  epsilon = cs.epsilon;
}

}  // namespace rf
