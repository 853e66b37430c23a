#include "scene/scene.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scene/bvh.h"
#include "shared/rf_math.h"

namespace rf {

static float3 to_f3(Vec3 v) { return make_float3(v.x, v.y, v.z); }

size_t CompiledScene::device_bytes() const {
  return nodes.size() * sizeof(RfBvhNode) + tris.size() * sizeof(RfTriangle) + normals.size() * sizeof(RfTriNormals) +
         materials.size() * sizeof(RfMaterial) + lights.size() * sizeof(RfLight);
}

CompiledScene compile_scene(const Scene& scene) {
  if (scene.materials.empty()) throw std::invalid_argument("scene '" + scene.name + "' has no materials");
  std::vector<float> verts;     // 9 floats per triangle
  std::vector<float> vnormals;  // 9 floats per triangle (zero: flat)
  std::vector<int> tri_mesh;
  for (size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& m = scene.meshes[mi];
    if (m.indices.size() % 3 != 0)
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": index count is not a multiple of 3");
    if (m.material < 0 || m.material >= static_cast<int>(scene.materials.size()))
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": material index out of range");
    if (!m.normals.empty() && m.normals.size() != m.positions.size())
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": normal count differs from vertex count");
    for (size_t i = 0; i < m.indices.size(); i += 3) {
      float3 p[3];
      for (int k = 0; k < 3; ++k) {
        uint32_t vi = m.indices[i + k];
        if (vi >= m.positions.size())
          throw std::invalid_argument("mesh " + std::to_string(mi) + ": vertex index " + std::to_string(vi) +
                                      " out of range");
        p[k] = to_f3(m.positions[vi]);
      }
      float3 c = cross(p[1] - p[0], p[2] - p[0]);
      if (!(dot(c, c) > 1e-24f)) continue;  // degenerate: no area, never hit
      for (int k = 0; k < 3; ++k) {
        verts.insert(verts.end(), {p[k].x, p[k].y, p[k].z});
        if (m.normals.empty()) {
          vnormals.insert(vnormals.end(), {0.0f, 0.0f, 0.0f});
        } else {
          Vec3 n = m.normals[m.indices[i + k]];
          vnormals.insert(vnormals.end(), {n.x, n.y, n.z});
        }
      }
      tri_mesh.push_back(static_cast<int>(mi));
    }
  }
  if (tri_mesh.empty()) throw std::invalid_argument("scene '" + scene.name + "' has no triangles with area");

  BvhBuildResult bvh = build_bvh(verts);
  CompiledScene cs;
  cs.nodes = std::move(bvh.nodes);
  cs.bvh_depth = bvh.depth;
  cs.epsilon = 5e-5f;  // relative: offset_origin() scales it by the coordinates' magnitude
  for (const MaterialDesc& md : scene.materials) {
    RfMaterial m{};
    m.albedo = make_float4(md.albedo.x, md.albedo.y, md.albedo.z, 0.0f);
    m.type = md.type;
    m.ior = md.ior;
    m.two_sided = md.two_sided ? 1 : 0;
    m.alpha = md.alpha;
    m.eta = make_float4(md.eta.x, md.eta.y, md.eta.z, 0.0f);
    m.k = make_float4(md.k.x, md.k.y, md.k.z, 0.0f);
    cs.materials.push_back(m);
  }
  const size_t n = bvh.order.size();
  cs.tris.resize(n);
  cs.normals.resize(n);
  double total_power = 0.0;
  for (size_t i = 0; i < n; ++i) {
    int t = bvh.order[i];
    const float* v = &verts[9 * t];
    const float* vn = &vnormals[9 * t];
    const Mesh& m = scene.meshes[tri_mesh[t]];
    float3 p0 = make_float3(v[0], v[1], v[2]);
    float3 e1 = make_float3(v[3], v[4], v[5]) - p0;
    float3 e2 = make_float3(v[6], v[7], v[8]) - p0;
    RfTriangle& tri = cs.tris[i];
    tri.v0 = f3_to_f4(p0, as_float(m.material));
    tri.e1 = f3_to_f4(e1, as_float(-1));
    tri.e2 = f3_to_f4(e2, 0.0f);
    RfTriNormals& nn = cs.normals[i];
    nn.n0 = make_float4(vn[0], vn[1], vn[2], 0.0f);
    nn.n1 = make_float4(vn[3], vn[4], vn[5], 0.0f);
    nn.n2 = make_float4(vn[6], vn[7], vn[8], 0.0f);
    float3 le = to_f3(m.emission);
    if (!f3_is_zero(le)) {
      RfLight l{};
      l.radiance = f3_to_f4(le, 0.0f);
      l.tri = static_cast<int>(i);
      l.area = 0.5f * length(cross(e1, e2));
      float power = RF_PI * l.area * luminance(le);  // radiant power of a Lambertian emitter
      if (!(power > 0.0f)) continue;
      total_power += power;
      l.pdf_select = power;  // normalized below
      tri.e1.w = as_float(static_cast<int>(cs.lights.size()));
      cs.lights.push_back(l);
    }
  }
  for (const PointLightDesc& pl : scene.point_lights) {
    RfLight l{};
    l.radiance = f3_to_f4(to_f3(pl.intensity), 0.0f);
    l.position = f3_to_f4(to_f3(pl.position), 0.0f);
    l.tri = -1;
    l.area = 0.0f;
    const float cut = pl.cutoff_degrees * RF_PI / 180.0f, beam = pl.beam_degrees * RF_PI / 180.0f;
    l.spot_axis = f3_to_f4(normalize(to_f3(pl.axis)), pl.cutoff_degrees >= 180.0f ? -1.0f : std::cos(cut));
    l.spot_beam = make_float4(std::cos(beam), cut, cut > beam ? 1.0f / (cut - beam) : 0.0f, 0.0f);
    // power for selection: the intensity over the cone out to the middle of the falloff
    float power = 2.0f * RF_PI * (1.0f - std::cos(0.5f * (cut + beam))) * luminance(to_f3(pl.intensity));
    if (!(power > 0.0f)) continue;
    total_power += power;
    l.pdf_select = power;
    cs.lights.push_back(l);
  }
  if (!scene.directional_lights.empty()) {
    // The bounding sphere of the geometry: light paths of a directional light start on its disk.
    float3 lo = make_float3(RF_INF, RF_INF, RF_INF), hi = -lo;
    for (size_t i = 0; i < verts.size(); i += 3) {
      float3 p = make_float3(verts[i], verts[i + 1], verts[i + 2]);
      lo = fmin(lo, p);
      hi = fmax(hi, p);
    }
    float3 c = (lo + hi) * 0.5f;
    float R = 0.5f * length(hi - lo) * 1.01f + 1e-4f;
    for (const DirectionalLightDesc& dl : scene.directional_lights) {
      RfLight l{};
      l.radiance = f3_to_f4(to_f3(dl.irradiance), 0.0f);
      l.position = f3_to_f4(normalize(to_f3(dl.direction)), 0.0f);
      l.spot_axis = f3_to_f4(c, R);
      l.tri = -2;
      float power = RF_PI * R * R * luminance(to_f3(dl.irradiance));  // the flux through the disk
      if (!(power > 0.0f)) continue;
      total_power += power;
      l.pdf_select = power;
      cs.lights.push_back(l);
    }
  }
  double acc = 0.0;
  for (RfLight& l : cs.lights) {
    acc += l.pdf_select;
    l.pdf_select = static_cast<float>(l.pdf_select / total_power);
    l.cdf = static_cast<float>(acc / total_power);
  }
  if (!cs.lights.empty()) cs.lights.back().cdf = 1.0f;
  return cs;
}

RfSceneView host_view(const CompiledScene& cs) {
  return RfSceneView{cs.nodes.data(),     cs.tris.data(),   cs.normals.data(),
                     cs.materials.data(), cs.lights.data(), static_cast<int>(cs.lights.size()),
                     cs.epsilon};
}

RfCamera make_camera(const CameraDesc& desc, int width, int height) {
  float3 eye = to_f3(desc.eye);
  float3 w = normalize(to_f3(desc.target) - eye);
  float3 u = normalize(cross(w, to_f3(desc.up)));
  float3 v = cross(u, w);
  RfCamera c{};
  c.pos = f3_to_f4(eye, 0.0f);
  c.u = f3_to_f4(u, 0.0f);
  c.v = f3_to_f4(v, 0.0f);
  c.w = f3_to_f4(w, 0.0f);
  // Resolve Mitsuba's fov_axis for this image size: tan_x / tan_y = width / height.
  const float t = std::tan(desc.fov_degrees * 0.5f * RF_PI / 180.0f);
  const float w_ = static_cast<float>(width), h_ = static_cast<float>(height);
  std::string axis = desc.fov_axis;
  if (axis == "smaller") axis = width <= height ? "x" : "y";
  if (axis == "larger") axis = width >= height ? "x" : "y";
  if (axis == "y")
    c.tan_x = t * w_ / h_;
  else if (axis == "diagonal")
    c.tan_x = t * w_ / std::sqrt(w_ * w_ + h_ * h_);
  else
    c.tan_x = t;
  c.tan_y = c.tan_x * h_ / w_;
  if (desc.mirror) c.u = f3_to_f4(-u, 0.0f);
  c.lens_radius = desc.lens_radius;
  c.focus_distance = desc.focus_distance;
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace rf
