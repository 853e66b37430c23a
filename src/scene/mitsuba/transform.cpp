#include "scene/mitsuba/transform.h"

#include <cmath>
#include <cstdio>

#include "scene/mitsuba/xml.h"
#include "shared/rf_math.h"

namespace rf::mitsuba {
namespace {

[[noreturn]] void fail(const std::string& file, int line, const std::string& what) {
  throw SceneError(file + ":" + std::to_string(line) + ": " + what);
}

void check_attributes(const std::string& file, int line, const std::string& tag,
                      const std::map<std::string, std::string>& a, std::initializer_list<const char*> allowed) {
  for (const auto& [k, v] : a) {
    bool ok = false;
    for (const char* n : allowed) ok = ok || k == n;
    if (!ok) fail(file, line, "<" + tag + ">: unknown attribute '" + k + "'");
  }
}

// x, y, z, or `value` (one number for all three, or three), each defaulting to `def`.
void xyz(const std::string& file, int line, const std::string& tag, const std::map<std::string, std::string>& a,
         double def, double v[3]) {
  v[0] = v[1] = v[2] = def;
  auto it = a.find("value");
  if (it != a.end()) {
    if (a.count("x") || a.count("y") || a.count("z")) fail(file, line, "<" + tag + ">: give either value or x, y, z");
    float3 p = parse_vec3(file, line, it->second);
    v[0] = p.x, v[1] = p.y, v[2] = p.z;
    return;
  }
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    auto f = a.find(names[i]);
    if (f != a.end()) v[i] = parse_number(file, line, f->second);
  }
}

float3 vec_attr(const std::string& file, int line, const std::string& tag, const std::map<std::string, std::string>& a,
                const char* key, bool required) {
  auto it = a.find(key);
  if (it == a.end()) {
    if (required) fail(file, line, "<" + tag + ">: missing attribute '" + std::string(key) + "'");
    return float3{};
  }
  auto v = parse_list(file, line, it->second);
  if (v.size() != 3) fail(file, line, "<" + tag + ">: '" + std::string(key) + "' needs three numbers");
  return {v[0], v[1], v[2]};
}

}  // namespace

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[4 * i + j] += a[4 * i + k] * b[4 * k + j];
  return r;
}

Mat4 translate_matrix(double x, double y, double z) {
  Mat4 m = identity();
  m[3] = x, m[7] = y, m[11] = z;
  return m;
}

Mat4 scale_matrix(double x, double y, double z) {
  Mat4 m = identity();
  m[0] = x, m[5] = y, m[10] = z;
  return m;
}

Transform operator*(const Transform& a, const Transform& b) { return {mul(a.m, b.m), mul(a.normal, b.normal)}; }

Mat4 inverse_transpose(const Mat4& m) {
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
  const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const double k = det != 0 ? 1.0 / det : 0.0;
  // (M^-1)^T = cofactor(M) / det(M)
  return {(e * i - f * h) * k,
          (f * g - d * i) * k,
          (d * h - e * g) * k,
          0,
          (c * h - b * i) * k,
          (a * i - c * g) * k,
          (b * g - a * h) * k,
          0,
          (b * f - c * e) * k,
          (c * d - a * f) * k,
          (a * e - b * d) * k,
          0,
          0,
          0,
          0,
          1};
}

Transform affine(const Mat4& m) { return {m, inverse_transpose(m)}; }

Transform transform_operation(const std::string& file, int line, const std::string& tag,
                              const std::map<std::string, std::string>& a) {
  if (tag == "translate" || tag == "scale") {
    check_attributes(file, line, tag, a, {"x", "y", "z", "value"});
    double v[3];
    xyz(file, line, tag, a, tag == "scale" ? 1.0 : 0.0, v);
    return affine(tag == "translate" ? translate_matrix(v[0], v[1], v[2]) : scale_matrix(v[0], v[1], v[2]));
  }
  if (tag == "rotate") {
    check_attributes(file, line, tag, a, {"x", "y", "z", "value", "angle"});
    double k[3];
    xyz(file, line, tag, a, 0.0, k);
    auto an = a.find("angle");
    if (an == a.end()) fail(file, line, "<rotate>: missing attribute 'angle'");
    if (k[0] == 0 && k[1] == 0 && k[2] == 0) fail(file, line, "<rotate>: the axis is zero");
    double ang = parse_number(file, line, an->second) * M_PI / 180.0;
    double s = std::sin(ang), c = std::cos(ang), t = 1 - c;
    // Rodrigues' formula c I + (1 - c) k k^T + s [k]x with k as given, counter-clockwise;
    // Mitsuba takes it for its own inverse transpose.
    Mat4 r = {t * k[0] * k[0] + c,
              t * k[0] * k[1] - s * k[2],
              t * k[0] * k[2] + s * k[1],
              0,
              t * k[0] * k[1] + s * k[2],
              t * k[1] * k[1] + c,
              t * k[1] * k[2] - s * k[0],
              0,
              t * k[0] * k[2] - s * k[1],
              t * k[1] * k[2] + s * k[0],
              t * k[2] * k[2] + c,
              0,
              0,
              0,
              0,
              1};
    return {r, r};
  }
  if (tag == "matrix") {
    check_attributes(file, line, tag, a, {"value"});
    auto it = a.find("value");
    if (it == a.end()) fail(file, line, "<matrix>: missing attribute 'value'");
    auto v = parse_list(file, line, it->second);
    Mat4 m = identity();
    if (v.size() == 9) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[4 * i + j] = v[3 * i + j];
    } else if (v.size() == 16) {
      for (int i = 0; i < 16; ++i) m[i] = v[i];
    } else {
      fail(file, line, "<matrix>: expected 9 or 16 numbers, got " + std::to_string(v.size()));
    }
    // Mitsuba keeps transforms affine (ScalarAffineTransform4d): a projective last row would
    // divide every point by its own w, and lose the geometry where w is 0.
    if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) {
      char row[128];
      std::snprintf(row, sizeof row, "%g %g %g %g", m[12], m[13], m[14], m[15]);
      fail(file, line, std::string("<matrix>: the last row must be 0 0 0 1 (a transform is affine), not ") + row);
    }
    return affine(m);
  }
  if (tag == "lookat") {
    check_attributes(file, line, tag, a, {"origin", "target", "up"});
    float3 o = vec_attr(file, line, tag, a, "origin", true), tg = vec_attr(file, line, tag, a, "target", true);
    float3 up = vec_attr(file, line, tag, a, "up", false);
    float3 dir = tg - o;
    if (!(dot(dir, dir) > 0)) fail(file, line, "<lookat>: origin and target coincide");
    dir = normalize(dir);
    if (up.x == 0 && up.y == 0 && up.z == 0) up = frame_from_normal(dir).s;  // Mitsuba's coordinate_system()
    float3 left = cross(up, dir);
    if (!(dot(left, left) > 1e-12f)) fail(file, line, "<lookat>: up is parallel to the view direction");
    left = normalize(left);
    float3 nup = cross(dir, left);
    // Mitsuba's look-at frame: columns left, up, forward, origin.
    return affine({left.x, nup.x, dir.x, o.x, left.y, nup.y, dir.y, o.y, left.z, nup.z, dir.z, o.z, 0, 0, 0, 1});
  }
  fail(file, line, "<" + tag + ">: not a transform operation (translate, rotate, scale, matrix, lookat)");
}

float3 xform_point(const Mat4& m, float3 p) {
  double w = m[12] * p.x + m[13] * p.y + m[14] * p.z + m[15];
  return {static_cast<float>((m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3]) / w),
          static_cast<float>((m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7]) / w),
          static_cast<float>((m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]) / w)};
}

float3 xform_vector(const Mat4& m, float3 v) {
  return {static_cast<float>(m[0] * v.x + m[1] * v.y + m[2] * v.z),
          static_cast<float>(m[4] * v.x + m[5] * v.y + m[6] * v.z),
          static_cast<float>(m[8] * v.x + m[9] * v.y + m[10] * v.z)};
}

float3 xform_normal(const Transform& t, float3 n) {
  const Mat4& m = t.normal;
  double r0 = m[0] * n.x + m[1] * n.y + m[2] * n.z, r1 = m[4] * n.x + m[5] * n.y + m[6] * n.z,
         r2 = m[8] * n.x + m[9] * n.y + m[10] * n.z;
  double l = std::sqrt(r0 * r0 + r1 * r1 + r2 * r2);
  if (!(l > 0)) return {0, 0, 0};
  return {static_cast<float>(r0 / l), static_cast<float>(r1 / l), static_cast<float>(r2 / l)};
}

double det3(const Mat4& m) {
  return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
}

}  // namespace rf::mitsuba
