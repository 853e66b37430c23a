// scene.h: the host scene description (what loaders produce) and the compiled scene (flat
// arrays and a BVH, what the device receives).
#pragma once
#include <string>
#include <vector>

#include "shared/rf_scene_view.h"
#include "shared/rf_types.h"

namespace rf {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct MaterialDesc {
  int type = RF_MAT_DIFFUSE;
  Vec3 albedo{0.5f, 0.5f, 0.5f};
  float ior = 1.5f;
  bool two_sided = true;          // scene files follow Mitsuba: one-sided unless wrapped in `twosided`
  float alpha = 0.1f;             // rough conductor: GGX roughness
  Vec3 eta{0, 0, 0}, k{1, 1, 1};  // rough conductor: complex index of refraction per channel
};

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // per vertex, optional (empty: flat shading)
  std::vector<uint32_t> indices;
  int material = 0;
  Vec3 emission;  // uniform radiance on the front side; zero: not an emitter
};

struct PointLightDesc {
  Vec3 position;
  Vec3 intensity;  // radiant intensity, W/sr per channel
  // A spot light (Mitsuba's `spot`): beam axis and angles in degrees; cutoff 180: a point light.
  Vec3 axis{0, 0, 1};
  float cutoff_degrees = 180.0f;
  float beam_degrees = 180.0f;
};

struct DirectionalLightDesc {
  Vec3 direction{0, -1, 0};  // the direction light travels
  Vec3 irradiance{1, 1, 1};  // W/m^2 on a surface facing it
};

struct CameraDesc {
  Vec3 eye{0, 0, 5};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_degrees = 40.0f;    // field of view along fov_axis
  std::string fov_axis = "x";   // Mitsuba's: x, y, diagonal, smaller, larger
  bool mirror = false;          // a mirroring sensor transform flips the image horizontally
  float lens_radius = 0.0f;     // thin lens aperture radius (0: a pinhole)
  float focus_distance = 1.0f;  // thin lens: distance of the plane in focus
};

// What a scene file asks of the render (the command line overrides each).
struct RenderHints {
  std::string integrator;  // empty: not given
  int max_depth = 0;       // 0: not given
  int rr_depth = -1;       // -1: not given
  uint64_t spp = 0;        // 0: not given
  uint32_t seed = 0;
  bool has_seed = false;
};

struct Scene {
  std::string name;
  RenderHints hints;
  std::vector<MaterialDesc> materials;
  std::vector<Mesh> meshes;
  std::vector<PointLightDesc> point_lights;
  std::vector<DirectionalLightDesc> directional_lights;
  CameraDesc camera;
  int default_width = 512;
  int default_height = 512;
};

struct CompiledScene {
  std::vector<RfBvhNode> nodes;
  std::vector<RfTriangle> tris;
  std::vector<RfTriNormals> normals;
  std::vector<RfMaterial> materials;
  std::vector<RfLight> lights;
  float epsilon = 1e-4f;
  int bvh_depth = 0;
  size_t device_bytes() const;
};

// Flattens meshes, validates, builds the BVH (binned SAH) and the emitter table.
// Throws std::invalid_argument for an unusable scene (no triangles, bad indices).
CompiledScene compile_scene(const Scene& scene);

RfCamera make_camera(const CameraDesc& desc, int width, int height);

// The compiled scene as the shared integrator code sees it, on the host (reference integrators
// and tests run the kernels' functions on it).
RfSceneView host_view(const CompiledScene& cs);

}  // namespace rf
