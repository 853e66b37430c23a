/* rf_pt.h: the path tracer's estimator for one camera path, shared by the OpenCL kernel
 * (kernels/rf_pt.cl) and the host reference used in tests.
 *
 * Unidirectional path tracing with next-event estimation, both strategies combined by the
 * power heuristic (docs/estimators.md, section "PT"). Path depth counts segments, as
 * Mitsuba's max_depth does: 1 = emitters seen directly, 2 = direct lighting, ...
 *
 * Sample dimensions: 0-1 image position; then RF_PT_DIMS_PER_BOUNCE per bounce, fixed
 * offsets so that each decision reads the same Sobol dimension in every path.
 */
#ifndef RF_PT_H
#define RF_PT_H
#include "rf_bsdf.h"
#include "rf_bvh.h"
#include "rf_light.h"
#include "rf_sobol.h"

#define RF_PT_DIMS_PER_BOUNCE 7u
#define RF_PT_FIRST_DIM 2u

typedef struct {
  float3 p;      /* hit point */
  float3 ng;     /* geometric normal, facing the incoming ray */
  float3 ns;     /* shading normal, same side as ng */
  int material;
  int light;     /* emitter index or -1 */
  int front;     /* 1: the ray hit the triangle's front (emitting) side */
} RfSurface;

RF_FN RfSurface surface_at(const RfSceneView* sc, RfHit h, float3 o, float3 d) {
  RfSurface s;
  RfTriangle t = sc->tris[h.tri];
  RfTriNormals nn = sc->normals[h.tri];
  s.p = o + d * h.t;
  float3 ng = tri_geometric_normal(t);
  s.front = dot(ng, d) < 0.0f;
  float b0 = 1.0f - h.b1 - h.b2;
  float3 ns = f4_xyz(nn.n0) * b0 + f4_xyz(nn.n1) * h.b1 + f4_xyz(nn.n2) * h.b2;
  float ls = dot(ns, ns);
  ns = ls > 0.0f ? ns * (1.0f / sqrt(ls)) : ng;
  if (!s.front) ng = -ng;
  if (dot(ns, ng) < 0.0f) ns = -ns;
  s.ng = ng;
  s.ns = ns;
  s.material = tri_material(t);
  s.light = tri_light(t);
  return s;
}

/* Offsets a ray origin off the surface, to the side of direction d. */
RF_FN float3 offset_origin(float3 p, float3 ng, float3 d, float eps) {
  float scale = eps * (1.0f + maxf(fabs(p.x), maxf(fabs(p.y), fabs(p.z))));
  return p + ng * (dot(d, ng) > 0.0f ? scale : -scale);
}

/* Radiance arriving at the camera along (o, d) for the sample `s`. */
RF_FN float3 pt_radiance(const RfSceneView* sc, float3 o, float3 d, RfSampler* smp, int max_depth, int rr_depth) {
  float3 L = f3_splat(0.0f);
  float3 beta = f3_splat(1.0f);
  int prev_delta = 1;     /* the camera vertex counts as specular: no MIS on direct hits */
  float prev_pdf = 0.0f;  /* solid-angle pdf of the last BSDF sample */
  float3 prev_p = o;
  for (int depth = 0; depth < max_depth; ++depth) {
    RfHit h = scene_intersect(sc, o, d);
    if (h.tri < 0) break;
    RfSurface surf = surface_at(sc, h, o, d);

    /* Emission found by BSDF sampling (or seen directly), weighted against NEE. */
    if (surf.light >= 0 && surf.front) {
      float3 Le = f4_xyz(sc->lights[surf.light].radiance);
      if (prev_delta) {
        L += beta * Le;
      } else {
        float3 dd = surf.p - prev_p;
        float dist2 = dot(dd, dd);
        float pdf_light = pdf_area_to_solid_angle(light_pdf_area(sc, surf.light), dist2, dot(surf.ng, -d));
        L += beta * Le * mis_power(prev_pdf, pdf_light);
      }
    }
    if (depth + 1 >= max_depth) break;

    RfMaterial m = sc->materials[surf.material];
    RfFrame fr = frame_from_normal(surf.ns);
    float3 wo = frame_to_local(fr, -d);
    uint dim = RF_PT_FIRST_DIM + RF_PT_DIMS_PER_BOUNCE * (uint)depth;
    int delta = bsdf_is_delta(m.type);

    /* Next-event estimation: one point on one emitter. */
    if (!delta && sc->num_lights > 0) {
      RfLightSample ls = light_sample(sc, sampler_get(smp, dim + 0u), sampler_get(smp, dim + 1u), sampler_get(smp, dim + 2u));
      float3 to = ls.p - surf.p;
      float dist2 = dot(to, to);
      float dist = sqrt(dist2);
      float3 wi_w = to * (1.0f / dist);
      float cos_l = -dot(wi_w, ls.n);
      if (cos_l > 0.0f && dot(wi_w, surf.ng) > 0.0f) {
        float3 wi = frame_to_local(fr, wi_w);
        float3 f = bsdf_eval(m, wo, wi);
        if (!f3_is_zero(f)) {
          float pdf_l = pdf_area_to_solid_angle(ls.pdf_area, dist2, cos_l);
          float3 org = offset_origin(surf.p, surf.ng, wi_w, sc->epsilon);
          float3 tgt = offset_origin(ls.p, ls.n, -wi_w, sc->epsilon);
          float3 seg = tgt - org;
          float seg_len = sqrt(dot(seg, seg));
          if (!scene_occluded(sc, org, seg * (1.0f / seg_len), seg_len)) {
            float w = mis_power(pdf_l, bsdf_pdf(m, wo, wi));
            L += beta * f * ls.radiance * (w / pdf_l);
          }
        }
      }
    }

    /* Continue the path by sampling the BSDF. */
    RfBsdfSample bs = bsdf_sample(m, wo, sampler_get(smp, dim + 3u), sampler_get(smp, dim + 4u), sampler_get(smp, dim + 5u));
    if (bs.pdf <= 0.0f || f3_is_zero(bs.weight)) break;
    float3 wi_w = frame_to_world(fr, bs.wi);
    /* reject samples that cross the geometric surface on the wrong side (shading normals) */
    int below = dot(wi_w, surf.ng) < 0.0f;
    if (below != bs.transmitted) break;
    beta *= bs.weight;
    prev_delta = bs.is_delta;
    prev_pdf = bs.pdf;
    prev_p = surf.p;
    o = offset_origin(surf.p, surf.ng, wi_w, sc->epsilon);
    d = wi_w;

    /* Russian roulette, survival probability from the throughput (pbrt-v4 14.1.4). */
    if (depth + 1 >= rr_depth) {
      float q = fmax(0.0f, 1.0f - f3_max_component(beta));
      if (sampler_get(smp, dim + 6u) < q) break;
      beta = beta * (1.0f / (1.0f - q));
    }
  }
  return L;
}

#endif
