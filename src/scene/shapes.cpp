#include "scene/shapes.h"

#include <cmath>

#include "shared/rf_math.h"

namespace rf::shapes {

Mesh rectangle() {
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Mesh cube() {
  static const float P[24][3] = {{1, -1, -1}, {1, -1, 1},   {-1, -1, 1}, {-1, -1, -1}, {1, 1, -1},   {-1, 1, -1},
                                 {-1, 1, 1},  {1, 1, 1},    {1, -1, -1}, {1, 1, -1},   {1, 1, 1},    {1, -1, 1},
                                 {1, -1, 1},  {1, 1, 1},    {-1, 1, 1},  {-1, -1, 1},  {-1, -1, 1},  {-1, 1, 1},
                                 {-1, 1, -1}, {-1, -1, -1}, {1, 1, -1},  {1, -1, -1},  {-1, -1, -1}, {-1, 1, -1}};
  static const float T[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  Mesh m;
  for (int v = 0; v < 24; ++v) {
    m.positions.push_back({P[v][0], P[v][1], P[v][2]});
    m.uvs.push_back({T[v % 4][0], T[v % 4][1]});
  }
  for (uint32_t f = 0; f < 6; ++f)
    m.indices.insert(m.indices.end(), {4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 3, 4 * f, 4 * f + 2});
  return m;
}

Mesh sphere(int rings, int segs) {
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    float th = RF_PI * i / rings;
    for (int j = 0; j <= segs; ++j) {
      float ph = 2.0f * RF_PI * j / segs;
      float3 n{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
      m.positions.push_back(n);
      m.normals.push_back(n);
      m.uvs.push_back({static_cast<float>(j) / segs, static_cast<float>(i) / rings});
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      uint32_t a = i * (segs + 1) + j, b = a + segs + 1;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

Mesh disk(int n) {
  // The rim's first vertex is repeated at angle 2 pi and the centre once per segment (at its
  // middle angle), so that v does not wrap inside a triangle.
  Mesh m;
  for (int k = 0; k <= n; ++k) {
    float a = 2.0f * RF_PI * k / n;
    m.positions.push_back({k == n ? 1.0f : std::cos(a), k == n ? 0.0f : std::sin(a), 0});
    m.normals.push_back({0, 0, 1});
    m.uvs.push_back({1.0f, static_cast<float>(k) / n});
  }
  for (int k = 0; k < n; ++k) {
    uint32_t c = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back({0, 0, 0});
    m.normals.push_back({0, 0, 1});
    m.uvs.push_back({0.0f, (k + 0.5f) / n});
    m.indices.insert(m.indices.end(), {c, static_cast<uint32_t>(k), static_cast<uint32_t>(k + 1)});
  }
  return m;
}

Mesh cylinder(int n) {
  Mesh m;
  for (int k = 0; k <= n; ++k) {
    float a = 2.0f * RF_PI * k / n;
    float c = k == n ? 1.0f : std::cos(a), s = k == n ? 0.0f : std::sin(a);
    for (int z = 0; z <= 1; ++z) {
      m.positions.push_back({c, s, static_cast<float>(z)});
      m.normals.push_back({c, s, 0});
      m.uvs.push_back({static_cast<float>(k) / n, static_cast<float>(z)});
    }
  }
  for (uint32_t k = 0; k < static_cast<uint32_t>(n); ++k) {
    uint32_t a = 2 * k, b = 2 * k + 2;  // a, b at z = 0; a + 1, b + 1 at z = 1
    m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
  }
  return m;
}

}  // namespace rf::shapes
