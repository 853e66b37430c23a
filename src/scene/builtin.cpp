#include "scene/builtin.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "scene/shapes.h"
#include "shared/rf_math.h"

namespace rf {
namespace {

#include "scene/teapot_data.inc"

float3 v3(float x, float y, float z) { return float3{x, y, z}; }

// Quad p0 p1 p2 p3 (counter-clockwise seen from the front, where the normal points).
void add_quad(Mesh& m, float3 p0, float3 p1, float3 p2, float3 p3) {
  uint32_t b = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), {p0, p1, p2, p3});
  m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

// Mitsuba's cube (scene/shapes.h, faces wound outward) of half-size (hx, hy, hz), rotated by
// `deg` about y, centred at c.
Mesh make_box(float3 c, float hx, float hy, float hz, float deg, int material) {
  float a = deg * RF_PI / 180.0f, ca = std::cos(a), sa = std::sin(a);
  Mesh m = shapes::cube();
  for (float3& p : m.positions) {
    float x = hx * p.x, y = hy * p.y, z = hz * p.z;
    p = v3(c.x + ca * x + sa * z, c.y + y, c.z - sa * x + ca * z);
  }
  m.material = material;
  return m;
}

// The Cornell box shell: floor y=0, ceiling y=2, back z=-1, red left, green right, open
// front; the light a small quad under the ceiling. Reflectances are the measured ones used by
MaterialDesc diffuse(float3 albedo) {
  MaterialDesc m;
  m.albedo = albedo;
  return m;
}

// Mitsuba's and pbrt's Cornell box scenes.
Scene cornell_shell(const std::string& name) {
  Scene s;
  s.name = name;
  s.materials = {
      diffuse(v3(0.725f, 0.71f, 0.68f)),  // 0 white
      diffuse(v3(0.63f, 0.065f, 0.05f)),  // 1 red
      diffuse(v3(0.14f, 0.45f, 0.091f)),  // 2 green
      diffuse(v3(0.78f, 0.78f, 0.78f)),   // 3 light housing
  };
  Mesh white;
  white.material = 0;
  add_quad(white, v3(-1, 0, 1), v3(1, 0, 1), v3(1, 0, -1), v3(-1, 0, -1));    // floor, up
  add_quad(white, v3(-1, 2, -1), v3(1, 2, -1), v3(1, 2, 1), v3(-1, 2, 1));    // ceiling, down
  add_quad(white, v3(-1, 0, -1), v3(1, 0, -1), v3(1, 2, -1), v3(-1, 2, -1));  // back, +z
  Mesh red;
  red.material = 1;
  add_quad(red, v3(-1, 0, 1), v3(-1, 0, -1), v3(-1, 2, -1), v3(-1, 2, 1));
  Mesh green;
  green.material = 2;
  add_quad(green, v3(1, 0, -1), v3(1, 0, 1), v3(1, 2, 1), v3(1, 2, -1));
  Mesh light;
  light.material = 3;
  light.emission = v3(17.0f, 12.0f, 4.0f);
  add_quad(light, v3(-0.24f, 1.98f, -0.19f), v3(0.24f, 1.98f, -0.19f), v3(0.24f, 1.98f, 0.19f),
           v3(-0.24f, 1.98f, 0.19f));  // faces down
  s.meshes = {white, red, green, light};
  s.camera.eye = v3(0.0f, 1.0f, 3.9f);
  s.camera.target = v3(0.0f, 1.0f, 0.0f);
  s.camera.up = v3(0.0f, 1.0f, 0.0f);
  s.camera.fov_degrees = 39.3077f;
  return s;
}

float3 bezier3(const float3 p[4], float t, float3* deriv) {
  float s = 1.0f - t;
  float b[4] = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  float db[4] = {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
  float3 r{}, d{};
  for (int i = 0; i < 4; ++i) {
    r.x += b[i] * p[i].x, r.y += b[i] * p[i].y, r.z += b[i] * p[i].z;
    d.x += db[i] * p[i].x, d.y += db[i] * p[i].y, d.z += db[i] * p[i].z;
  }
  if (deriv) *deriv = d;
  return r;
}

// A sphere (Mitsuba's tessellation, scene/shapes.h) at c of radius r.
Mesh make_sphere(float3 c, float r, int rings, int segments, int material) {
  Mesh m = shapes::sphere(rings, segments);
  for (float3& p : m.positions) p = c + p * r;
  m.material = material;
  return m;
}

}  // namespace

Mesh tessellate_teapot(int n) {
  Mesh m;
  for (int pi = 0; pi < 32; ++pi) {
    float3 cp[4][4];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const float* p = k_teapot_points[k_teapot_patches[pi][4 * i + j] - 1];
        cp[i][j] = v3(p[0], p[1], p[2]);
      }
    uint32_t base = static_cast<uint32_t>(m.positions.size());
    // The surface normal du x dv at (u, v); zero where a derivative vanishes (rows of equal
    // control points: the lid's knob, the bottom's centre, some patch seams).
    auto normal_at = [&](float u, float v, float3* pos_out) {
      float3 rows[4], drows[4];
      for (int i = 0; i < 4; ++i) rows[i] = bezier3(cp[i], v, &drows[i]);
      float3 du, dv;
      float3 pos = bezier3(rows, u, &du);
      dv = bezier3(drows, u, nullptr);  // the rows' v-derivatives, interpolated in u
      if (pos_out) *pos_out = pos;
      return cross(make_float3(du.x, du.y, du.z), make_float3(dv.x, dv.y, dv.z));
    };
    std::vector<bool> degenerate;
    for (int a = 0; a <= n; ++a) {
      for (int b = 0; b <= n; ++b) {
        float u = static_cast<float>(a) / n, v = static_cast<float>(b) / n;
        float3 pos;
        float3 nn = normal_at(u, v, &pos);
        float len = length(nn);
        degenerate.push_back(!(len > 1e-5f));
        if (!(len > 1e-5f)) nn = make_float3(0.0f, 0.0f, 1.0f), len = 1.0f;  // replaced below
        m.positions.push_back(pos);
        m.normals.push_back(v3(nn.x / len, nn.y / len, nn.z / len));
      }
    }
    // Where du x dv vanishes, the normal of the surrounding grid cells, oriented as du x dv.
    auto P = [&](int a, int b) {
      float3 q = m.positions[base + a * (n + 1) + b];
      return make_float3(q.x, q.y, q.z);
    };
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        if (!degenerate[a * (n + 1) + b]) continue;
        float3 acc = make_float3(0.0f, 0.0f, 0.0f);
        for (int ca = std::max(0, a - 1); ca <= std::min(n - 1, a); ++ca)
          for (int cb = std::max(0, b - 1); cb <= std::min(n - 1, b); ++cb) {
            // the cell's two diagonals span it whatever corner collapses
            acc = acc + cross(P(ca + 1, cb + 1) - P(ca, cb), P(ca, cb + 1) - P(ca + 1, cb));
          }
        float l = length(acc);
        if (l > 0.0f) m.normals[base + a * (n + 1) + b] = v3(acc.x / l, acc.y / l, acc.z / l);
      }
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        uint32_t i0 = base + a * (n + 1) + b, i1 = i0 + 1, i2 = i0 + (n + 1), i3 = i2 + 1;
        m.indices.insert(m.indices.end(), {i0, i2, i3, i0, i3, i1});
      }
  }
  return m;
}

std::vector<std::string> builtin_scene_names() { return {"cornell-box", "cornell-teapot", "cornell-glass", "furnace"}; }

Scene builtin_scene(const std::string& name) {
  if (name == "cornell-box") {
    Scene s = cornell_shell(name);
    s.meshes.push_back(make_box(v3(0.33f, 0.3f, 0.37f), 0.3f, 0.3f, 0.3f, -17.0f, 0));
    s.meshes.push_back(make_box(v3(-0.335f, 0.6f, -0.29f), 0.3f, 0.6f, 0.3f, 17.0f, 0));
    return s;
  }
  if (name == "cornell-teapot") {
    Scene s = cornell_shell(name);
    MaterialDesc white;
    white.albedo = v3(0.8f, 0.8f, 0.8f);
    s.materials.push_back(white);
    Mesh t = tessellate_teapot(12);
    // z-up to y-up (a rotation about x), scaled to the box, turned 30 degrees to show the spout.
    const float scale = 0.24f, a = 30.0f * RF_PI / 180.0f, ca = std::cos(a), sa = std::sin(a);
    for (size_t i = 0; i < t.positions.size(); ++i) {
      float3 p = t.positions[i], n = t.normals[i];
      float3 q = v3((p.x - 0.26f) * scale, p.z * scale, -p.y * scale);
      float3 nq = v3(n.x, n.z, -n.y);
      t.positions[i] = v3(ca * q.x + sa * q.z, q.y, -sa * q.x + ca * q.z - 0.1f);
      t.normals[i] = v3(ca * nq.x + sa * nq.z, nq.y, -sa * nq.x + ca * nq.z);
    }
    t.material = static_cast<int>(s.materials.size()) - 1;
    s.meshes.push_back(t);
    return s;
  }
  if (name == "cornell-glass") {
    // A glass sphere over the diffuse floor under a small light: the caustic below the sphere
    // is reached by light paths, hardly by camera paths.
    Scene s = cornell_shell(name);
    Mesh& light = s.meshes[3];
    light.positions = {v3(-0.1f, 1.98f, -0.1f), v3(0.1f, 1.98f, -0.1f), v3(0.1f, 1.98f, 0.1f), v3(-0.1f, 1.98f, 0.1f)};
    light.emission = v3(17.0f * 4.56f, 12.0f * 4.56f, 4.0f * 4.56f);  // the classic light's power on 1/4.56 of its area
    MaterialDesc glass;
    glass.type = RF_MAT_GLASS;
    glass.albedo = v3(1.0f, 1.0f, 1.0f);
    glass.ior = 1.5f;
    s.materials.push_back(glass);
    s.meshes.push_back(make_sphere(v3(0.0f, 0.55f, 0.0f), 0.4f, 48, 96, static_cast<int>(s.materials.size()) - 1));
    return s;
  }
  if (name == "furnace") return furnace_scene(0.5f, 1.0f);
  std::string list;
  for (const auto& n : builtin_scene_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("--scene " + name + ": unknown built-in scene (known: " + list + ")");
}

Scene furnace_scene(float albedo, float radiance) {
  Scene s;
  s.name = "furnace";
  s.materials = {diffuse(v3(albedo, albedo, albedo))};
  // make_box winds its faces outward; reversing every triangle makes them all face (and
  // emit) into the box.
  Mesh box = make_box(v3(0, 0, 0), 1, 1, 1, 0.0f, 0);
  for (size_t i = 0; i < box.indices.size(); i += 3) std::swap(box.indices[i + 1], box.indices[i + 2]);
  box.emission = v3(radiance, radiance, radiance);
  s.meshes = {box};
  s.camera.eye = v3(0.0f, 0.0f, 0.5f);
  s.camera.target = v3(0.0f, 0.0f, -1.0f);
  s.camera.fov_degrees = 60.0f;
  return s;
}

}  // namespace rf
