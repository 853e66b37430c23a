/* rf_test.cl: entry points that run shared functions on the device so that tests can
   compare them with the same functions compiled for the host (device parity). */
#include "rf_bsdf.h"
#include "rf_bvh.h"
#include "rf_morton.h"
#include "rf_pt.h"
#include "rf_record.h"
#include "rf_sobol.h"
#include "rf_texture.h"

#ifndef offsetof
#define offsetof(t, m) __builtin_offsetof(t, m)
#endif

/* sizeof and offsets of the boundary structs, in the order tests/test_device.cpp expects */
__kernel void layout_probe(__global uint* out) {
  uint i = 0;
  out[i++] = sizeof(RfBvhNode);
  out[i++] = offsetof(RfBvhNode, offset);
  out[i++] = offsetof(RfBvhNode, count);
  out[i++] = sizeof(RfTriangle);
  out[i++] = offsetof(RfTriangle, e2);
  out[i++] = sizeof(RfTriNormals);
  out[i++] = sizeof(RfMaterial);
  out[i++] = offsetof(RfMaterial, type);
  out[i++] = offsetof(RfMaterial, ior);
  out[i++] = sizeof(RfLight);
  out[i++] = offsetof(RfLight, tri);
  out[i++] = offsetof(RfLight, cdf);
  out[i++] = sizeof(RfCamera);
  out[i++] = offsetof(RfCamera, tan_x);
  out[i++] = offsetof(RfCamera, height);
  out[i++] = sizeof(RfBatchParams);
  out[i++] = offsetof(RfBatchParams, count);
  out[i++] = offsetof(RfBatchParams, scene_epsilon);
  out[i++] = offsetof(RfMaterial, texture);
  out[i++] = offsetof(RfMaterial, nonlinear);
  out[i++] = offsetof(RfLight, env_height);
  out[i++] = sizeof(RfTexture);
  out[i++] = offsetof(RfTexture, bilinear);
  out[i++] = sizeof(RfTriUV);
  out[i++] = offsetof(RfBatchParams, env_light);
  out[i++] = offsetof(RfMaterial, opacity_texture);
  out[i++] = offsetof(RfCamera, sample_border);
  out[i++] = offsetof(RfBatchParams, bounce);
  out[i++] = sizeof(RfChainParams);
  out[i++] = offsetof(RfChainParams, chains);
  out[i++] = offsetof(RfChainParams, b);
  out[i++] = offsetof(RfChainParams, large_density);
  out[i++] = offsetof(RfMaterial, lobes2);
  out[i++] = offsetof(RfMaterial, lobe_textures);
  out[i++] = offsetof(RfMaterial, map);
  out[i++] = offsetof(RfMaterial, map_texture);
  out[i++] = offsetof(RfMaterial, blend_texture);
  out[i++] = offsetof(RfMaterial, blend_weight);
  out[i++] = offsetof(RfCamera, shift_x);
  out[i++] = offsetof(RfLight, type);
  out[i++] = sizeof(RfLightPath);
  out[i++] = offsetof(RfLightPath, light_flags);
}

__kernel void sobol_probe(__global const ulong* index, __global const uint* dim, uint seed, __global float* out,
                          __global uint* bits) {
  uint j = get_global_id(0);
  out[j] = sobol_sample(index[j], dim[j], seed);
  bits[j] = sobol_bits((uint)index[j], dim[j] % RF_SOBOL_DIMS);
}

__kernel void morton_record_probe(__global const uint* xy, __global uint* morton, __global float4* rec) {
  uint j = get_global_id(0);
  uint x = xy[2 * j], y = xy[2 * j + 1];
  morton[j] = morton_encode(x, y);
  rec[j] = record_make((float3)(1.0f, 2.0f, 3.0f), x, y);
}

/* in: wo.xyz, u.xyz per item; out: wi.xyz + pdf, weight.xyz + delta */
__kernel void bsdf_probe(RfMaterial m, __global const float* data, __global const float4* wo, __global const float4* u,
                         __global float4* out) {
  uint j = get_global_id(0);
  float3 w = (float3)(wo[j].x, wo[j].y, wo[j].z);
  RfBsdfSample s = bsdf_sample(&m, data, w, u[j].x, u[j].y, u[j].z, RF_RADIANCE);
  float3 e = bsdf_eval(&m, data, w, s.wi, RF_RADIANCE);
  out[3 * j + 0] = (float4)(s.wi.x, s.wi.y, s.wi.z, s.pdf);
  out[3 * j + 1] = (float4)(s.weight.x, s.weight.y, s.weight.z, (float)s.is_delta);
  out[3 * j + 2] = (float4)(e.x, e.y, e.z, bsdf_pdf(&m, data, w, s.wi));
}

/* textures and the environment: in = uv.xy (texture) or direction.xyz (environment) */
__kernel void texture_probe(__global const RfTexture* texs, __global const float* data, __global const RfLight* lights,
                            int tex, int env, __global const float4* in, __global float4* out) {
  uint j = get_global_id(0);
  float4 a = in[j];
  float3 t = texture_eval(texs, data, tex, (float2)(a.x, a.y));
  float3 d = (float3)(a.x, a.y, a.z);
  float3 e = env_radiance(texs, data, lights[env], d);
  out[2 * j] = (float4)(t.x, t.y, t.z, env_pdf(data, lights[env], d));
  out[2 * j + 1] = (float4)(e.x, e.y, e.z, 0.0f);
}

/* bump and normal maps (rf_bump.h): per item in = [ng, back], [ns, uv.x], [dp/du, uv.y], [dp/dv, -],
   [w, -], [u_lobe, u1, u2, -]; out = [the frame's normal for camera-side w, the factor toward ns],
   [the light side's sample from w: wi, pdf], [its weight, the light side's pdf toward wi],
   [the heights' gradient at uv, the form of wi, -] */
__kernel void map_probe(RfMaterial m, __global const RfTexture* texs, __global const float* data,
                        __global const float4* in, __global float4* out) {
  uint j = get_global_id(0);
  __global const float4* a = in + 6 * j;
  float3 ng = a[0].xyz, ns = a[1].xyz, dpdu = a[2].xyz, dpdv = a[3].xyz, w = a[4].xyz;
  float2 uv = (float2)(a[1].w, a[2].w);
  RfFrame u;
  u.n = ns;
  u.s = normalize(dpdu - ns * dot(ns, dpdu));
  u.t = cross(ns, u.s);
  RfMap mp = map_at(texs, data, &m, uv, u, dpdu, dpdv, ng, a[0].w != 0.0f, (m.flags & RF_BSDF_ORIENTED) != 0u);
  RfShading sh = map_shading_for(mp, w);
  RfMapSample ms = map_light_sample(&m, data, mp, w, a[5].x, a[5].y, a[5].z);
  float2 g = m.map == RF_MAP_BUMP ? texture_grad1(texs, data, m.map_texture, uv) : (float2)(0.0f, 0.0f);
  out[4 * j + 0] = (float4)(sh.f.n, shading_factor(sh, ns));
  out[4 * j + 1] = (float4)(ms.bs.wi, ms.bs.pdf);
  out[4 * j + 2] = (float4)(ms.bs.weight, map_light_pdf(&m, data, mp, w, ms.bs.wi));
  out[4 * j + 3] = (float4)(g.x, g.y, (float)ms.at.state, 0.0f);
}

/* closest hit of rays (o, d) against a scene */
__kernel void intersect_probe(__global const RfBvhNode* nodes, __global const RfTriangle* tris,
                              __global const float4* rays, __global float4* out) {
  uint j = get_global_id(0);
  RfSceneView sc;
  sc.nodes = nodes;
  sc.tris = tris;
  sc.normals = 0;
  sc.materials = 0;
  sc.lights = 0;
  sc.uvs = 0;
  sc.textures = 0;
  sc.data = 0;
  sc.env_light = -1;
  sc.num_lights = 0;
  sc.epsilon = 0.0f;
  float3 o = (float3)(rays[2 * j].x, rays[2 * j].y, rays[2 * j].z);
  float3 d = (float3)(rays[2 * j + 1].x, rays[2 * j + 1].y, rays[2 * j + 1].z);
  RfHit h = scene_intersect(&sc, o, d);
  out[j] = (float4)(h.t, h.b1, h.b2, as_float(h.tri));
}
