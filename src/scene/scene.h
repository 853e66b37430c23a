// scene.h: the host scene description (what loaders produce) and the compiled scene (flat
// arrays and a BVH, what the device receives).
#pragma once
#include <string>
#include <vector>

#include "shared/rf_scene_view.h"
#include "shared/rf_types.h"

namespace rf {

struct MaterialDesc {
  int type = RF_MAT_DIFFUSE;
  float3 albedo{0.5f, 0.5f, 0.5f};       // diffuse reflectance, or specular reflectance
  int texture = -1;                      // Scene::textures index of `albedo`, -1: constant
  float ior = 1.5f;                      // interior / exterior
  bool two_sided = true;                 // scene files follow Mitsuba: one-sided unless wrapped in `twosided`
  float alpha_u = 0.1f, alpha_v = 0.1f;  // microfacet roughness (tangent, bitangent)
  int distribution = RF_DIST_GGX;
  float3 eta{0, 0, 0}, k{1, 1, 1};  // conductors: complex index of refraction per channel (0 + 1i: a mirror)
  float3 spec{1, 1, 1};             // dielectrics: specular transmittance; plastics: specular reflectance
  bool nonlinear = false;           // plastics
  float opacity = 1.0f;             // Mitsuba's `mask`: probability of scattering (1: opaque)
  int opacity_texture = -1;         // Scene::textures index of `opacity` (its luminance), -1: constant
  // Mitsuba's `principled` (rf_bsdf_principled.h; albedo is its base_color, ior its eta, alpha_u
  // and alpha_v come from roughness and anisotropic): its other parameters, Mitsuba's defaults.
  struct Principled {
    float roughness = 0.5f, metallic = 0, spec_trans = 0, spec_tint = 0, sheen = 0, sheen_tint = 0;
    float clearcoat = 0, clearcoat_gloss = 0, flatness = 0;
    float rate_diffuse = 1, rate_specular = 1, rate_clearcoat = 1;  // the lobes' sampling rates
    float anisotropic = 0;
    // principledthin: diff_trans (in [0, 2]; in the metallic slot of `textures`) and the
    // sampling rates of its specular and diffuse transmission (rate_specular: its reflection)
    float diff_trans = 0, rate_transmission = 1, rate_diffuse_transmission = 1;
    // Scene::textures indices (their luminance), -1: constant: roughness, anisotropic, then
    // metallic, spec_trans, spec_tint, sheen, sheen_tint, clearcoat, clearcoat_gloss, flatness
    int textures[10] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  } principled;
  // Mitsuba's `bumpmap` or `normalmap` around the BSDF (rf_bump.h)
  int map = RF_MAP_NONE;
  int map_texture = -1;  // Scene::textures index: heights (bump) or tangent-space normals
  float map_scale = 1.0f;
  unsigned map_flags = 0;  // RF_MAPF_*
  // Mitsuba's `blendbsdf` (type RF_MAT_BLEND): Scene::materials indices of the materials of
  // weight 0 and weight 1, the weight (constant, or a texture's luminance), the nesting depth;
  // a `twosided` of two BSDFs (RF_MAT_TWO_FACED): the front's and the back's materials
  int blend[2] = {-1, -1};
  float blend_weight = 0.5f;
  int blend_texture = -1;
  int blend_depth = 0;  // 1: a blend of two non-blends
};

// An image or procedural texture; texels are linear RGB, row 0 the image's top row.
struct TextureDesc {
  int type = RF_TEX_BITMAP;
  int width = 0, height = 0;
  std::vector<float> texels;  // width * height * 3
  int wrap = RF_WRAP_REPEAT;
  bool bilinear = true;
  float3 color0{0.4f, 0.4f, 0.4f}, color1{0.2f, 0.2f, 0.2f};  // checkerboard
  float to_uv[6] = {1, 0, 0, 0, 1, 0};                        // rows of the 2x3 uv transform
  float3 mean() const;                                        // average color (sampling weights)
};

// The environment: constant radiance, or a latitude-longitude map times `radiance`.
struct EnvironmentDesc {
  bool present = false;
  float3 radiance{1, 1, 1};                         // constant: the radiance; map: the scale
  int texture = -1;                                 // Scene::textures index of the map, -1: constant
  float to_local[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // world-to-map rotation, row-major
};

struct Mesh {
  std::vector<float3> positions;
  std::vector<float3> normals;  // per vertex, optional (empty: flat shading)
  std::vector<float2> uvs;      // per vertex, optional
  std::vector<uint32_t> indices;
  int material = 0;
  float3 emission;            // radiance on the front side (times the texture's); zero: not an emitter
  int emission_texture = -1;  // Scene::textures index of a textured radiance, -1: uniform
};

struct PointLightDesc {
  float3 position;
  float3 intensity;  // radiant intensity, W/sr per channel
  // A spot light (Mitsuba's `spot`): beam axis and angles in degrees; cutoff 180: a point light.
  float3 axis{0, 0, 1};
  float cutoff_degrees = 180.0f;
  float beam_degrees = 180.0f;
};

struct DirectionalLightDesc {
  float3 direction{0, -1, 0};  // the direction light travels
  float3 irradiance{1, 1, 1};  // W/m^2 on a surface facing it
};

struct CameraDesc {
  float3 eye{0, 0, 5};
  float3 target{0, 0, 0};
  float3 up{0, 1, 0};
  float fov_degrees = 40.0f;    // field of view along fov_axis
  std::string fov_axis = "x";   // Mitsuba's: x, y, diagonal, smaller, larger
  bool mirror = false;          // a mirroring sensor transform flips the image horizontally
  float lens_radius = 0.0f;     // thin lens aperture radius (0: a pinhole)
  float focus_distance = 1.0f;  // thin lens: distance of the plane in focus
  float near_clip = 1e-2f;      // camera rays see only what lies between the clip planes
  float far_clip = 1e4f;        // (depth along the view axis; Mitsuba's defaults)
  // Mitsuba's crop window: the image is the window crop_width x crop_height at (crop_x, crop_y)
  // of a film_width x film_height film (0: no window, the image is the whole film).
  int film_width = 0, film_height = 0;
  int crop_x = 0, crop_y = 0, crop_width = 0, crop_height = 0;
  // Mitsuba's principal_point_offset_x/y: the principal point's offset from the film's centre,
  // in fractions of the film (docs/estimators.md, "Camera window").
  float principal_x = 0.0f, principal_y = 0.0f;
};

// The reconstruction filter of the film (Mitsuba's rfilter): pixel p's value is the
// filter-weighted mean of the image around its centre (docs/estimators.md, "Filters").
enum class FilterType { Box, Tent, Gaussian };
struct FilterDesc {
  FilterType type = FilterType::Box;  // (a Mitsuba file without an rfilter gets Mitsuba's gaussian)
  float radius = 0.5f;                // support half-width in pixels (box 0.5, tent 1, gaussian 4 stddev)
  float stddev = 0.5f;                // gaussian
  bool sample_border = false;         // hdrfilm's sample_border: samples beyond the image edge count too
};

// max_depth -1 (Mitsuba's "unlimited"): paths end by Russian roulette or by leaving the
// scene, and the light pass ends its batch when the last path has ended.
constexpr int kUnlimitedDepth = 1 << 30;

// What a scene file asks of the render (the command line overrides each).
struct RenderHints {
  std::string integrator;  // empty: not given
  int max_depth = 0;       // 0: not given
  int rr_depth = -1;       // -1: not given
  uint64_t spp = 0;        // 0: not given
  uint32_t seed = 0;
  bool has_seed = false;
  bool hide_emitters = false;  // camera rays pass through area emitters, and see no environment
  float large_step = -1.0f;    // pssmlt, mmlt (rayfilm's extension): -1: not given
  uint64_t bootstrap = 0;      // 0: not given
  uint32_t chains = 0;         // 0: not given
  double time_limit = 0;       // seconds; 0: none (Mitsuba's integrator `timeout`)
};

struct Scene {
  std::string name;
  RenderHints hints;
  std::vector<MaterialDesc> materials;
  std::vector<Mesh> meshes;
  std::vector<PointLightDesc> point_lights;
  std::vector<DirectionalLightDesc> directional_lights;
  std::vector<TextureDesc> textures;
  EnvironmentDesc environment;
  CameraDesc camera;
  FilterDesc filter;
  int default_width = 512;
  int default_height = 512;
  std::vector<std::string> warnings;  // what a loader skipped or changed, one line each
  // Every file the loader read (scene files, meshes, images, spectra) and who named it: a
  // render's outputs may not replace one (util/paths.h, FileRoles).
  struct Input {
    std::string path, what;
  };
  std::vector<Input> inputs;
};

// The ray origins' offset from a surface, relative: offset_origin() (rf_math.h) scales it by
// the coordinates' magnitude.
constexpr float kSceneEpsilon = 5e-5f;

struct CompiledScene {
  std::vector<RfBvhNode> nodes;
  std::vector<RfTriangle> tris;
  std::vector<RfTriNormals> normals;
  std::vector<RfMaterial> materials;
  std::vector<RfLight> lights;
  std::vector<RfTriUV> uvs;
  std::vector<RfTexture> textures;
  std::vector<float> data;  // texels, environment distributions, rough plastic tables
  // Host only: the three vertices (9 floats) of each triangle of `tris`, exactly as the meshes
  // give them (not rebuilt from the edges), for ray engines that want shared vertices to match.
  std::vector<float> positions;
  int env_light = -1;
  float epsilon = kSceneEpsilon;
  int bvh_depth = 0;
  size_t device_bytes() const;
};

// Whether anything in the scene emits: an area emitter, a point, spot or directional light, or
// an environment, of radiance above 0 (a textured one counts).
bool emits_light(const Scene& scene);

// Whether the triangle (a, b, c) has an area a ray can hit (compile_scene drops the others).
bool triangle_has_area(float3 a, float3 b, float3 c);
// The triangles of `m` that have one.
size_t triangles_with_area(const Mesh& m);

// Flattens meshes, validates, builds the BVH (binned SAH) and the emitter table.
// Throws std::invalid_argument for an unusable scene (no triangles, bad indices).
// own_bvh false: for a device with its own ray engine (the native device's Embree), the BVH
// is one leaf over every triangle in input order (correct, slow to traverse; nothing else
// changes), which spares the SAH build of large meshes.
CompiledScene compile_scene(const Scene& scene, bool own_bvh = true);
// A material's device fields and flags as compile_scene() gives them, without the tables that
// need the whole scene (rough plastics' coats): what the loader asks of a nested BSDF.
RfMaterial material_fields(const MaterialDesc& md);

// The device camera for an image of width x height with the film's reconstruction filter.
RfCamera make_camera(const CameraDesc& desc, int width, int height, const FilterDesc& filter = FilterDesc{});

// The compiled scene as the shared integrator code sees it, on the host (reference integrators
// and tests run the kernels' functions on it).
RfSceneView host_view(const CompiledScene& cs);

}  // namespace rf
