#include "scene/mitsuba_xml.h"

#include <cmath>

#include "scene/mesh_io.h"
#include "scene/mitsuba/builder.h"
#include "scene/mitsuba/xml.h"
#include "shared/rf_math.h"

namespace rf {
namespace {

std::string stem(const std::string& path) {
  size_t s = path.find_last_of('/');
  std::string f = s == std::string::npos ? path : path.substr(s + 1);
  size_t d = f.find_last_of('.');
  return d == std::string::npos ? f : f.substr(0, d);
}

}  // namespace

Scene load_mitsuba_xml(const std::string& path, const std::map<std::string, std::string>& defines) {
  mitsuba::Document doc = mitsuba::parse_document(path, defines);
  Scene scene;
  scene.name = stem(path);
  scene.inputs = doc.files;
  mitsuba::Builder(doc, scene).build();
  return scene;
}

Scene load_mesh_scene(const std::string& path) {
  Scene s;
  s.name = stem(path);
  s.inputs.push_back({path, "the scene file"});
  Mesh mesh = load_mesh_file(path, path);
  float3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const float3& p : mesh.positions) {
    lo = fmin(lo, p);
    hi = fmax(hi, p);
  }
  float3 c = (lo + hi) * 0.5f;
  float radius = 0.5f * length(hi - lo);
  if (!std::isfinite(radius))
    throw SceneError(path + ": mesh " + path + ": its extent overflows float (coordinates near 3.4e38)");
  if (triangles_with_area(mesh) == 0)
    throw SceneError(path + ": mesh " + path + ": all " + std::to_string(mesh.indices.size() / 3) +
                     " of its triangles have zero area: there is nothing to see");
  if (!(radius > 0)) throw SceneError(path + ": the mesh has no extent");
  MaterialDesc md;
  md.albedo = {0.7f, 0.7f, 0.7f};
  md.two_sided = true;
  s.materials = {md, MaterialDesc{}};
  mesh.material = 0;
  // Camera on +z of the bounding sphere (y up), far enough for the sphere to fill the view.
  s.camera.fov_degrees = 40.0f;
  float dist = radius / std::sin(0.5f * 40.0f * RF_PI / 180.0f) * 1.05f;
  s.camera.eye = {c.x, c.y + 0.3f * radius, c.z + dist};
  s.camera.target = c;
  s.camera.up = {0, 1, 0};
  s.camera.near_clip = 1e-4f * dist;
  s.camera.far_clip = 1e4f * dist;
  // A square area light behind and above the camera, facing the mesh.
  Mesh light;
  light.material = 1;
  light.emission = {3.0f, 3.0f, 3.0f};
  float3 lc{c.x + 0.5f * dist, c.y + 1.2f * dist, c.z + dist};
  float3 w = normalize(c - lc), u = normalize(cross(w, float3{0, 1, 0})), v = cross(u, w);
  float hs = radius;
  auto P = [&](float a, float b) { return lc + u * a + v * b; };
  light.positions = {P(-hs, -hs), P(-hs, hs), P(hs, hs), P(hs, -hs)};
  light.indices = {0, 1, 2, 0, 2, 3};
  // wind so that the normal cross(e1, e2) points along w (toward the mesh)
  float3 e1 = light.positions[1] - light.positions[0], e2 = light.positions[2] - light.positions[0];
  if (dot(cross(e1, e2), w) < 0) light.indices = {0, 2, 1, 0, 3, 2};
  s.meshes = {mesh, light};
  return s;
}

}  // namespace rf
