#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "scene/bvh.h"
#include "shared/rf_bsdf.h"
#include "shared/rf_math.h"

namespace rf {

static float3 to_f3(float3 v) { return make_float3(v.x, v.y, v.z); }
static float mean3(float3 v) { return (v.x + v.y + v.z) / 3.0f; }

float3 TextureDesc::mean() const {
  if (type == RF_TEX_CHECKER)
    return {0.5f * (color0.x + color1.x), 0.5f * (color0.y + color1.y), 0.5f * (color0.z + color1.z)};
  double acc[3] = {0, 0, 0};
  for (size_t i = 0; i + 2 < texels.size(); i += 3)
    for (int c = 0; c < 3; ++c) acc[c] += texels[i + c];
  double n = std::max<double>(1.0, texels.size() / 3.0);
  return {static_cast<float>(acc[0] / n), static_cast<float>(acc[1] / n), static_cast<float>(acc[2] / n)};
}

namespace {

// Diffuse reflectance of a smooth interface with relative index eta, 2 int F(mu) mu dmu
// (midpoint rule; F is smooth but for the kink at the critical angle).
float fresnel_diffuse_reflectance(float eta) {
  const int n = 20000;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    float mu = (i + 0.5f) / n;
    acc += fresnel_r(mu, eta) * mu;
  }
  return static_cast<float>(2.0 * acc / n);
}

// Reflected and transmitted energy of a rough dielectric interface lit from a direction of
// cosine mu (single scattering, Smith): the expectations over the visible normals m of
// F(wo.m) G1(reflected, m) and (1 - F(wo.m)) G1(refracted, m), by stratified samples of the
// distribution's own sampler reweighted to the visible normals where it samples D cos.
void rough_interface_albedo(const RfMaterial& m, float mu, float& R, float& T) {
  RfMicrofacet md = material_microfacet(&m);
  mu = std::max(mu, 1e-4f);  // below, the grazing direction loses float precision
  float3 wo = make_float3(std::sqrt(std::max(0.0f, 1.0f - mu * mu)), 0.0f, mu);
  const int g = 128;
  double r = 0, t = 0;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      float3 h = microfacet_sample(md, wo, (i + 0.5f) / g, (j + 0.5f) / g);
      float c = dot(wo, h);
      if (!(c > 0.0f)) continue;
      double w = md.type == RF_DIST_GGX ? 1.0 : microfacet_g1(md, wo, h) * c / (wo.z * h.z);
      float cos_t;
      float F = fresnel_dielectric(c, m.ior, &cos_t);
      float3 wr = h * (2.0f * c) - wo;
      r += w * F * microfacet_g1(md, wr, h);
      if (F < 1.0f) {
        float3 wt = refract_facet(wo, h, c, cos_t, m.ior);
        t += w * (1.0f - F) * microfacet_g1(md, wt, h);
      }
    }
  R = static_cast<float>(r / (g * g));
  T = static_cast<float>(t / (g * g));
}

// Rough plastics with the same coat share one table: (distribution, alpha, ior) -> (offset, Fdr).
using CoatCache = std::map<std::tuple<int, float, float>, std::pair<int, float>>;

}  // namespace

RfMaterial material_fields(const MaterialDesc& md) {
  RfMaterial m{};
  m.albedo = make_float4(md.albedo.x, md.albedo.y, md.albedo.z, 0.0f);
  m.type = md.type;
  m.ior = md.ior;
  m.two_sided = md.two_sided ? 1 : 0;
  m.alpha_u = md.alpha_u;
  m.alpha_v = md.alpha_v;
  m.distribution = md.distribution;
  m.texture = md.texture;
  m.table = -1;
  m.eta = make_float4(md.eta.x, md.eta.y, md.eta.z, 0.0f);
  m.k = make_float4(md.k.x, md.k.y, md.k.z, 0.0f);
  m.spec = make_float4(md.spec.x, md.spec.y, md.spec.z, 0.0f);
  m.nonlinear = md.nonlinear ? 1 : 0;
  m.opacity = md.opacity;
  m.opacity_texture = md.opacity_texture;
  if (md.type == RF_MAT_PRINCIPLED) {
    const MaterialDesc::Principled& p = md.principled;
    m.lobes = make_float4(p.metallic, p.spec_trans, p.spec_tint, p.sheen);
    m.lobes2 = make_float4(p.sheen_tint, p.clearcoat, p.clearcoat_gloss, p.flatness);
    m.spec = make_float4(p.rate_diffuse, p.rate_specular, p.rate_clearcoat, p.roughness);
    m.k = make_float4(p.anisotropic, 0.0f, 0.0f, 0.0f);
    m.roughness_texture = p.textures[0];
    m.anisotropic_texture = p.textures[1];
    for (int i = 0; i < 8; ++i) m.lobe_textures[i] = p.textures[2 + i];
  } else if (md.type == RF_MAT_PRINCIPLED_THIN) {  // the layout of rf_bsdf_principled_thin.h
    const MaterialDesc::Principled& p = md.principled;
    m.lobes = make_float4(p.diff_trans, p.spec_trans, p.spec_tint, p.sheen);
    m.lobes2 = make_float4(p.sheen_tint, 0.0f, 0.0f, p.flatness);
    m.spec = make_float4(p.rate_diffuse, p.rate_specular, p.rate_transmission, p.roughness);
    m.k = make_float4(p.anisotropic, p.rate_diffuse_transmission, 0.0f, 0.0f);
    m.roughness_texture = p.textures[0];
    m.anisotropic_texture = p.textures[1];
    for (int i = 0; i < 8; ++i) m.lobe_textures[i] = p.textures[2 + i];
  } else {
    m.roughness_texture = m.anisotropic_texture = -1;
    for (int& t : m.lobe_textures) t = -1;
  }
  m.map = md.map;
  m.map_texture = md.map_texture;
  m.map_scale = md.map_scale;
  m.map_flags = md.map_flags;
  m.blend0 = md.blend[0];
  m.blend1 = md.blend[1];
  m.blend_weight = md.blend_weight;
  m.blend_texture = md.blend_texture;
  m.flags = bsdf_flags(m);
  return m;
}

namespace {

RfMaterial compile_material(const MaterialDesc& md, const Scene& scene, std::vector<float>& data, CoatCache& coats) {
  RfMaterial m = material_fields(md);
  if (md.type == RF_MAT_PLASTIC || md.type == RF_MAT_ROUGH_PLASTIC) {
    // Sample the coating in proportion to the mean specular and diffuse reflectances (Mitsuba).
    float3 d = md.texture >= 0 ? scene.textures.at(md.texture).mean() : md.albedo;
    float s_mean = mean3(md.spec), d_mean = mean3(d);
    m.spec.w = s_mean + d_mean > 0.0f ? s_mean / (s_mean + d_mean) : 0.5f;
    if (md.type == RF_MAT_PLASTIC) {
      m.fdr_int = fresnel_diffuse_reflectance(1.0f / md.ior);
    } else {
      auto key = std::make_tuple(md.distribution, md.alpha_u, md.ior);
      auto it = coats.find(key);
      if (it != coats.end()) {
        m.table = it->second.first;
        m.fdr_int = it->second.second;
        return m;
      }
      // The coating's transmittance at 64 cosines, and its internal reflectance: the mean of
      // R(mu) mu over the same cosines, seen from inside (1 / eta), times 2 (Mitsuba's).
      m.table = static_cast<int>(data.size());
      RfMaterial inside = m;
      inside.ior = 1.0f / md.ior;
      double internal = 0;
      for (int i = 0; i < RF_ROUGH_TABLE_SIZE; ++i) {
        float mu = std::max(1e-6f, static_cast<float>(i) / (RF_ROUGH_TABLE_SIZE - 1));
        float R, T;
        rough_interface_albedo(m, mu, R, T);
        data.push_back(T);
        rough_interface_albedo(inside, mu, R, T);
        internal += R * mu;
      }
      m.fdr_int = static_cast<float>(2.0 * internal / RF_ROUGH_TABLE_SIZE);
      coats[key] = {m.table, m.fdr_int};
    }
  }
  return m;
}

// The sampling distribution of an environment map (rf_texture.h): per bilinear cell, the
// brightest of its four texels times the cell's solid angle. False for a black map (no light).
bool build_env_distribution(const TextureDesc& t, std::vector<float>& data, RfLight& l) {
  const int W = t.width, R = t.height - 1;
  l.env_width = W;
  l.env_height = R;
  l.env_dist = static_cast<int>(data.size());
  auto lum = [&](int x, int y) {
    const float* p = &t.texels[3 * (static_cast<size_t>(y) * W + (x % W))];
    return luminance(make_float3(p[0], p[1], p[2]));
  };
  std::vector<double> cell(static_cast<size_t>(W) * R), row(R, 0.0);
  for (int y = 0; y < R; ++y) {
    double band = std::cos(RF_PI * y / R) - std::cos(RF_PI * (y + 1) / R);
    for (int x = 0; x < W; ++x) {
      float mx = std::max(std::max(lum(x, y), lum(x + 1, y)), std::max(lum(x, y + 1), lum(x + 1, y + 1)));
      cell[static_cast<size_t>(y) * W + x] = std::max(0.0f, mx) * band;
      row[y] += cell[static_cast<size_t>(y) * W + x];
    }
  }
  double total = 0;
  for (double r : row) total += r;
  if (!(total > 0)) return false;
  double acc = 0;
  for (int y = 0; y < R; ++y) {
    acc += row[y];
    data.push_back(static_cast<float>(acc / total));
  }
  data[l.env_dist + R - 1] = 1.0f;
  for (int y = 0; y < R; ++y) {
    double a = 0;
    size_t start = data.size();
    for (int x = 0; x < W; ++x) {
      a += cell[static_cast<size_t>(y) * W + x];
      data.push_back(row[y] > 0 ? static_cast<float>(a / row[y]) : static_cast<float>(x + 1) / W);
    }
    data[start + W - 1] = 1.0f;
  }
  return true;
}

}  // namespace

size_t CompiledScene::device_bytes() const {
  return nodes.size() * sizeof(RfBvhNode) + tris.size() * sizeof(RfTriangle) + normals.size() * sizeof(RfTriNormals) +
         materials.size() * sizeof(RfMaterial) + lights.size() * sizeof(RfLight) + uvs.size() * sizeof(RfTriUV) +
         textures.size() * sizeof(RfTexture) + data.size() * sizeof(float);
}

bool emits_light(const Scene& scene) {
  auto positive = [](float3 c) { return c.x > 0 || c.y > 0 || c.z > 0; };
  for (const Mesh& m : scene.meshes)
    if ((positive(m.emission) || m.emission_texture >= 0) && triangles_with_area(m) > 0) return true;
  for (const PointLightDesc& l : scene.point_lights)
    if (positive(l.intensity)) return true;
  for (const DirectionalLightDesc& l : scene.directional_lights)
    if (positive(l.irradiance)) return true;
  return scene.environment.present && positive(scene.environment.radiance);
}

bool triangle_has_area(float3 a, float3 b, float3 c) {
  const float3 n = cross(b - a, c - a);
  return dot(n, n) > 1e-24f;
}

size_t triangles_with_area(const Mesh& m) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    if (a < m.positions.size() && b < m.positions.size() && c < m.positions.size() &&
        triangle_has_area(m.positions[a], m.positions[b], m.positions[c]))
      ++n;
  }
  return n;
}

CompiledScene compile_scene(const Scene& scene, bool own_bvh) {
  if (scene.materials.empty()) throw std::invalid_argument("scene '" + scene.name + "' has no materials");
  std::vector<float> verts;     // 9 floats per triangle
  std::vector<float> vnormals;  // 9 floats per triangle (zero: flat)
  std::vector<float> vuvs;      // 6 floats per triangle (barycentric without uv)
  std::vector<int> tri_mesh;
  for (size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& m = scene.meshes[mi];
    if (m.indices.size() % 3 != 0)
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": index count is not a multiple of 3");
    if (m.material < 0 || m.material >= static_cast<int>(scene.materials.size()))
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": material index out of range");
    if (!m.normals.empty() && m.normals.size() != m.positions.size())
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": normal count differs from vertex count");
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
      throw std::invalid_argument("mesh " + std::to_string(mi) + ": uv count differs from vertex count");
    for (size_t i = 0; i < m.indices.size(); i += 3) {
      float3 p[3];
      for (int k = 0; k < 3; ++k) {
        uint32_t vi = m.indices[i + k];
        if (vi >= m.positions.size())
          throw std::invalid_argument("mesh " + std::to_string(mi) + ": vertex index " + std::to_string(vi) +
                                      " out of range");
        p[k] = to_f3(m.positions[vi]);
      }
      if (!triangle_has_area(p[0], p[1], p[2])) continue;  // degenerate: never hit
      for (int k = 0; k < 3; ++k) {
        verts.insert(verts.end(), {p[k].x, p[k].y, p[k].z});
        if (m.normals.empty()) {
          vnormals.insert(vnormals.end(), {0.0f, 0.0f, 0.0f});
        } else {
          float3 n = m.normals[m.indices[i + k]];
          vnormals.insert(vnormals.end(), {n.x, n.y, n.z});
        }
        // without texture coordinates the parameterization is barycentric, as in Mitsuba
        // (mesh.cpp): textures are looked up at (b1, b2) and dp/du, dp/dv are the edges
        static const float2 corner[3] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
        float2 uv = m.uvs.empty() ? corner[k] : m.uvs[m.indices[i + k]];
        vuvs.insert(vuvs.end(), {uv.x, uv.y});
      }
      tri_mesh.push_back(static_cast<int>(mi));
    }
  }
  if (tri_mesh.empty()) throw std::invalid_argument("scene '" + scene.name + "' has no triangles with area");

  BvhBuildResult bvh;
  if (own_bvh) {
    bvh = build_bvh(verts);
  } else {
    RfBvhNode leaf{};
    for (int k = 0; k < 3; ++k) leaf.bmin[k] = INFINITY, leaf.bmax[k] = -INFINITY;
    for (size_t i = 0; i < verts.size(); ++i) {
      leaf.bmin[i % 3] = std::min(leaf.bmin[i % 3], verts[i]);
      leaf.bmax[i % 3] = std::max(leaf.bmax[i % 3], verts[i]);
    }
    bvh.order.resize(verts.size() / 9);
    for (size_t i = 0; i < bvh.order.size(); ++i) bvh.order[i] = static_cast<int>(i);
    leaf.offset = 0;
    leaf.count = static_cast<int>(bvh.order.size());
    bvh.nodes = {leaf};
    bvh.depth = 1;
  }
  CompiledScene cs;
  cs.nodes = std::move(bvh.nodes);
  cs.bvh_depth = bvh.depth;
  cs.epsilon = kSceneEpsilon;
  for (const TextureDesc& td : scene.textures) {
    RfTexture t{};
    t.type = td.type;
    t.width = td.width;
    t.height = td.height;
    t.wrap = td.wrap;
    t.bilinear = td.bilinear ? 1 : 0;
    t.color0 = f3_to_f4(to_f3(td.color0), 0.0f);
    t.color1 = f3_to_f4(to_f3(td.color1), 0.0f);
    t.uv_row0 = make_float4(td.to_uv[0], td.to_uv[1], td.to_uv[2], 0.0f);
    t.uv_row1 = make_float4(td.to_uv[3], td.to_uv[4], td.to_uv[5], 0.0f);
    t.offset = static_cast<int>(cs.data.size());
    if (td.type == RF_TEX_BITMAP) {
      if (td.width < 1 || td.height < 1 || td.texels.size() != static_cast<size_t>(td.width) * td.height * 3)
        throw std::invalid_argument("texture with inconsistent size");
      cs.data.insert(cs.data.end(), td.texels.begin(), td.texels.end());
    }
    cs.textures.push_back(t);
  }
  CoatCache coats;
  for (const MaterialDesc& md : scene.materials) {
    if (md.texture >= static_cast<int>(scene.textures.size()) ||
        md.opacity_texture >= static_cast<int>(scene.textures.size()) ||
        md.map_texture >= static_cast<int>(scene.textures.size()) || (md.map != RF_MAP_NONE && md.map_texture < 0))
      throw std::invalid_argument("material texture index out of range");
    if (md.type == RF_MAT_BLEND || md.type == RF_MAT_TWO_FACED) {
      const int n = static_cast<int>(scene.materials.size());
      if (md.blend[0] < 0 || md.blend[0] >= n || md.blend[1] < 0 || md.blend[1] >= n ||
          md.blend_texture >= static_cast<int>(scene.textures.size()) || md.blend_depth < 1 ||
          md.blend_depth > RF_MAX_BLEND_DEPTH || scene.materials[md.blend[0]].blend_depth >= md.blend_depth ||
          scene.materials[md.blend[1]].blend_depth >= md.blend_depth)
        throw std::invalid_argument("blend or two-faced material: part, texture or depth out of range");
    }
    cs.materials.push_back(compile_material(md, scene, cs.data, coats));
  }
  std::map<int, float3> emission_means;  // textured emitters: the mean of each texture
  for (const Mesh& m : scene.meshes)
    if (m.emission_texture >= 0) {
      if (m.emission_texture >= static_cast<int>(scene.textures.size()))
        throw std::invalid_argument("emission texture index out of range");
      if (!emission_means.count(m.emission_texture))
        emission_means[m.emission_texture] = scene.textures[m.emission_texture].mean();
    }
  const size_t n = bvh.order.size();
  cs.tris.resize(n);
  cs.normals.resize(n);
  cs.uvs.resize(n);
  cs.positions.resize(9 * n);
  double total_power = 0.0;
  for (size_t i = 0; i < n; ++i) {
    int t = bvh.order[i];
    const float* v = &verts[9 * t];
    std::copy(v, v + 9, &cs.positions[9 * i]);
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
    const float* vt = &vuvs[6 * t];
    cs.uvs[i].uv01 = make_float4(vt[0], vt[1], vt[2], vt[3]);
    cs.uvs[i].uv2 = make_float4(vt[4], vt[5], 0.0f, 0.0f);
    float3 le = to_f3(m.emission);
    if (!f3_is_zero(le)) {
      RfLight l{};
      l.radiance = f3_to_f4(le, 0.0f);
      l.type = RF_LIGHT_AREA;
      l.tri = static_cast<int>(i);
      l.texture = m.emission_texture;
      l.area = 0.5f * length(cross(e1, e2));
      // radiant power of a Lambertian emitter (of the texture's mean radiance: any positive
      // weight keeps NEE unbiased, this one keeps it close to proportional)
      float3 mean = m.emission_texture >= 0 ? le * to_f3(emission_means.at(m.emission_texture)) : le;
      float power = RF_PI * l.area * luminance(mean);
      if (!(power > 0.0f)) continue;
      total_power += power;
      l.pdf_select = power;  // normalized below
      tri.e1.w = as_float(static_cast<int>(cs.lights.size()));
      cs.lights.push_back(l);
    }
  }
  for (const PointLightDesc& pl : scene.point_lights) {
    RfLight l{};
    l.texture = -1;
    l.radiance = f3_to_f4(to_f3(pl.intensity), 0.0f);
    l.position = f3_to_f4(to_f3(pl.position), 0.0f);
    l.type = RF_LIGHT_POINT;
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
  if (!scene.directional_lights.empty() || scene.environment.present) {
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
      l.texture = -1;
      l.radiance = f3_to_f4(to_f3(dl.irradiance), 0.0f);
      l.position = f3_to_f4(normalize(to_f3(dl.direction)), 0.0f);
      l.spot_axis = f3_to_f4(c, R);
      l.type = RF_LIGHT_DIRECTIONAL;
      l.tri = -1;
      float power = RF_PI * R * R * luminance(to_f3(dl.irradiance));  // the flux through the disk
      if (!(power > 0.0f)) continue;
      total_power += power;
      l.pdf_select = power;
      cs.lights.push_back(l);
    }
    if (scene.environment.present) {
      const EnvironmentDesc& env = scene.environment;
      RfLight l{};
      l.type = RF_LIGHT_ENV;
      l.tri = -1;
      l.radiance = f3_to_f4(to_f3(env.radiance), 0.0f);
      l.spot_axis = f3_to_f4(c, R);
      l.env_row0 = make_float4(env.to_local[0], env.to_local[1], env.to_local[2], 0.0f);
      l.env_row1 = make_float4(env.to_local[3], env.to_local[4], env.to_local[5], 0.0f);
      l.env_row2 = make_float4(env.to_local[6], env.to_local[7], env.to_local[8], 0.0f);
      l.texture = env.texture;
      float mean_lum = luminance(to_f3(env.radiance));
      if (env.texture >= 0) {
        const TextureDesc& t = scene.textures.at(env.texture);
        if (t.width < 2 || t.height < 3) throw std::invalid_argument("an environment map needs at least 2x3 texels");
        if (!build_env_distribution(t, cs.data, l)) mean_lum = 0.0f;  // black: emits nothing
        mean_lum *= luminance(to_f3(t.mean()));
      }
      // the flux through the disk from one hemisphere of the average radiance
      float power = RF_PI * RF_PI * R * R * mean_lum;
      if (power > 0.0f) {
        total_power += power;
        l.pdf_select = power;
        cs.env_light = static_cast<int>(cs.lights.size());
        cs.lights.push_back(l);
      }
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
  RfSceneView v{};
  v.nodes = cs.nodes.data();
  v.tris = cs.tris.data();
  v.normals = cs.normals.data();
  v.materials = cs.materials.data();
  v.lights = cs.lights.data();
  v.uvs = cs.uvs.data();
  v.textures = cs.textures.data();
  v.data = cs.data.data();
  v.num_lights = static_cast<int>(cs.lights.size());
  v.epsilon = cs.epsilon;
  v.env_light = cs.env_light;
  return v;
}

RfCamera make_camera(const CameraDesc& desc, int width, int height, const FilterDesc& filter) {
  float3 eye = to_f3(desc.eye);
  float3 w = normalize(to_f3(desc.target) - eye);
  float3 u = normalize(cross(w, to_f3(desc.up)));
  float3 v = cross(u, w);
  RfCamera c{};
  c.pos = f3_to_f4(eye, 0.0f);
  c.u = f3_to_f4(u, 0.0f);
  c.v = f3_to_f4(v, 0.0f);
  c.w = f3_to_f4(w, 0.0f);
  // The whole film in pixels of this image, and the image's place in it: the image is the
  // whole film unless the scene gives a crop window, which keeps its share of the film at any
  // image size (docs/estimators.md, "Camera window").
  double film_w = width, film_h = height, off_x = 0, off_y = 0;
  if (desc.crop_width > 0 && desc.crop_height > 0) {
    const double sx = static_cast<double>(width) / desc.crop_width, sy = static_cast<double>(height) / desc.crop_height;
    film_w = desc.film_width * sx;
    film_h = desc.film_height * sy;
    off_x = desc.crop_x * sx;
    off_y = desc.crop_y * sy;
  }
  // Resolve Mitsuba's fov_axis for the whole film: T_x / T_y = film_w / film_h.
  const double t = std::tan(desc.fov_degrees * 0.5 * M_PI / 180.0);
  std::string axis = desc.fov_axis;
  if (axis == "smaller") axis = film_w <= film_h ? "x" : "y";
  if (axis == "larger") axis = film_w >= film_h ? "x" : "y";
  double tx;
  if (axis == "y")
    tx = t * film_w / film_h;
  else if (axis == "diagonal")
    tx = t * film_w / std::sqrt(film_w * film_w + film_h * film_h);
  else
    tx = t;
  const double ty = tx * film_h / film_w;
  c.tan_x = static_cast<float>(tx * width / film_w);
  c.tan_y = static_cast<float>(ty * height / film_h);
  c.shift_x = static_cast<float>(tx * (2.0 * (off_x + 0.5 * width) / film_w - 1.0 + 2.0 * desc.principal_x));
  c.shift_y = static_cast<float>(ty * (1.0 - 2.0 * (off_y + 0.5 * height) / film_h - 2.0 * desc.principal_y));
  if (desc.mirror) c.u = f3_to_f4(-u, 0.0f);
  c.lens_radius = desc.lens_radius;
  c.focus_distance = desc.focus_distance;
  c.near_clip = desc.near_clip;
  c.far_clip = desc.far_clip;
  c.width = width;
  c.height = height;
  switch (filter.type) {
    case FilterType::Box:
      c.filter = RF_FILTER_BOX;
      c.filter_radius = 0.5f;
      break;
    case FilterType::Tent:
      c.filter = RF_FILTER_TENT;
      c.filter_radius = filter.radius;
      break;
    case FilterType::Gaussian:
      c.filter = RF_FILTER_GAUSSIAN;
      c.filter_radius = 4.0f * filter.stddev;  // Mitsuba's cut-off
      c.filter_alpha = -1.0f / (2.0f * filter.stddev * filter.stddev);
      c.filter_bias = std::exp(c.filter_alpha * c.filter_radius * c.filter_radius);
      break;
  }
  c.sample_border = filter.sample_border ? 1 : 0;
  return c;
}

}  // namespace rf
