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
#include "rf_bump.h"
#include "rf_bvh.h"
#include "rf_camera.h"
#include "rf_light.h"
#include "rf_record.h"
#include "rf_sobol.h"
#include "rf_texture.h"

#define RF_PT_DIMS_PER_BOUNCE 7u
#define RF_PT_FIRST_DIM 4u /* after the image position (0-1) and the lens point (2-3) */

/* One strategy of one path length, for multiplexed MLT (rf_mlt.h): `only` = 0 keeps every
   contribution; RF_ONLY(k, s) keeps only that of strategy s for paths of k segments (their
   MIS weights unchanged). The strategies of IBPT (docs/estimators.md): */
#define RF_STRATEGY_EMISSION 1 /* (a) the camera path hits an emitter */
#define RF_STRATEGY_NEE 2      /* (b) next-event estimation from the camera path */
#define RF_STRATEGY_LIGHT 3    /* (c) the light path connected to the camera */
#define RF_ONLY(k, s) (((k) << 2) | (s))
RF_FN int strategy_kept(int only, int segments, int strategy) {
  return only == 0 || only == RF_ONLY(segments, strategy);
}

typedef struct {
  float3 p;        /* hit point */
  float3 ng;       /* geometric normal, facing the incoming ray */
  float3 ns;       /* shading normal, same side as ng */
  float3 ns_front; /* shading normal on the triangle's front side (outside, for a closed mesh) */
  int tri;         /* the triangle and the barycentrics of the hit (texture coordinates are */
  float b1, b2;    /* looked up only where a material needs them: surface_uv()) */
  int material;
  int light; /* emitter index or -1 */
  int front; /* 1: the ray hit the triangle's front (emitting) side */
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
  if (dot(ns, ng) < 0.0f) ns = -ns; /* shading normal on the front side */
  s.ns_front = ns;
  if (!s.front) {
    ng = -ng;
    ns = -ns;
  }
  s.ng = ng;
  s.ns = ns;
  s.material = tri_material(t);
  s.light = tri_light(t);
  s.tri = h.tri;
  s.b1 = h.b1;
  s.b2 = h.b2;
  return s;
}

/* Texture coordinates at the hit, interpolated from the triangle's vertices. */
RF_FN float2 surface_uv(const RfSceneView* sc, RfSurface s) { return tri_uv(sc, s.tri, s.b1, s.b2); }

/* Mitsuba's surface derivatives dp/du and dp/dv (mesh.cpp): from the triangle's texture
   coordinates (a mesh without them has the barycentric ones, as in Mitsuba), or, where those
   are degenerate, the basis around the geometric normal (front side). docs/materials.md M.1. */
RF_FN void surface_dp_duv(const RfSceneView* sc, RfSurface s, float3* dpdu, float3* dpdv) {
  RfTriUV tu = sc->uvs[s.tri];
  RfTriangle t = sc->tris[s.tri];
  float du1 = tu.uv01.z - tu.uv01.x, dv1 = tu.uv01.w - tu.uv01.y;
  float du2 = tu.uv2.x - tu.uv01.x, dv2 = tu.uv2.y - tu.uv01.y;
  float det = du1 * dv2 - du2 * dv1;
  if (det != 0.0f) {
    float inv = 1.0f / det;
    *dpdu = (f4_xyz(t.e1) * dv2 - f4_xyz(t.e2) * dv1) * inv;
    *dpdv = (f4_xyz(t.e2) * du1 - f4_xyz(t.e1) * du2) * inv;
  } else {
    RfFrame g = frame_from_normal(tri_geometric_normal(t));
    *dpdu = g.s;
    *dpdv = g.t;
  }
}

/* The material at a surface point, its textured reflectance and opacity looked up.
 *
 * A blend (Mitsuba's blendbsdf, f = (1 - w) f_0 + w f_1, docs/materials.md B.1) is resolved
 * here to one of its two materials, material 1 with probability w: the vertex then scatters,
 * connects and weighs its MIS as that material alone. Every strategy that can produce a vertex
 * chooses with the same probabilities, so the expected contribution is the blend's (B.2). The
 * choice takes the lobe number *u_lobe and leaves in it a fresh uniform number for the chosen
 * material's own lobe choice (as a mask does for its null lobe). A two-faced material
 * (Mitsuba's twosided of two BSDFs) is resolved here too, to the one of the side hit (B.4). */
RF_FN RfMaterial material_at(const RfSceneView* sc, RfSurface s, float* u_lobe) {
  RfMaterial m = sc->materials[s.material];
  for (int level = 0; level < RF_MAX_BLEND_DEPTH && (m.type == RF_MAT_BLEND || m.type == RF_MAT_TWO_FACED); ++level) {
    if (m.type == RF_MAT_TWO_FACED) { /* the side the ray arrived on (B.4) */
      m = sc->materials[s.front ? m.blend0 : m.blend1];
      continue;
    }
    float w = m.blend_weight;
    if (m.blend_texture >= 0)
      w = clamp(luminance(texture_eval(sc->textures, sc->data, m.blend_texture, surface_uv(sc, s))), 0.0f, 1.0f);
    float u = *u_lobe;
    int pick = m.blend0;
    if (u < w) {
      pick = m.blend1;
      u = u / w;
    } else {
      u = (u - w) / (1.0f - w); /* u >= w, u < 1: 1 - w > 0 */
    }
    *u_lobe = fmin(u, RF_ONE_MINUS_EPSILON);
    m = sc->materials[pick];
  }
  if ((m.flags & RF_BSDF_NEEDS_UV) == 0u) return m;
  float2 uv = surface_uv(sc, s);
  if (m.texture >= 0) m.albedo = f3_to_f4(texture_eval(sc->textures, sc->data, m.texture, uv), 0.0f);
  if (m.opacity_texture >= 0)
    m.opacity = clamp(luminance(texture_eval(sc->textures, sc->data, m.opacity_texture, uv)), 0.0f, 1.0f);
  if (m.type == RF_MAT_PRINCIPLED || m.type == RF_MAT_PRINCIPLED_THIN) {
    float v[8];
    const int thin = m.type == RF_MAT_PRINCIPLED_THIN;
    for (int i = 0; i < 8; ++i) {
      /* principledthin's diff_trans (slot 0) ranges over [0, 2], its eta (slot 5) above 0 */
      const float lo = thin && i == 5 ? 1e-3f : 0.0f, hi = thin && i == 0 ? 2.0f : thin && i == 5 ? RF_INF : 1.0f;
      v[i] = m.lobe_textures[i] >= 0
                 ? clamp(luminance(texture_eval(sc->textures, sc->data, m.lobe_textures[i], uv)), lo, hi)
                 : -1.0f;
    }
    if (thin && v[5] >= 0.0f) m.ior = v[5], v[5] = -1.0f;
    if (v[0] >= 0.0f) m.lobes.x = v[0];
    if (v[1] >= 0.0f) m.lobes.y = v[1];
    if (v[2] >= 0.0f) m.lobes.z = v[2];
    if (v[3] >= 0.0f) m.lobes.w = v[3];
    if (v[4] >= 0.0f) m.lobes2.x = v[4];
    if (v[5] >= 0.0f) m.lobes2.y = v[5];
    if (v[6] >= 0.0f) m.lobes2.z = v[6];
    if (v[7] >= 0.0f) m.lobes2.w = v[7];
    float r = m.roughness_texture >= 0
                  ? clamp(luminance(texture_eval(sc->textures, sc->data, m.roughness_texture, uv)), 0.0f, 1.0f)
                  : m.spec.w;
    float a = m.anisotropic_texture >= 0
                  ? clamp(luminance(texture_eval(sc->textures, sc->data, m.anisotropic_texture, uv)), 0.0f, 1.0f)
                  : m.k.x; /* k.x: the constant anisotropic (principled) */
    m = principled_at(m, r, a);
  }
  return m;
}

/* The material at a path vertex whose lobe number is dimension `dim` of `smp`: a blend takes
   that number now (material_at); *u_lobe is then what it leaves, else -1, and lobe_number()
   fetches it only when the vertex samples (one Sobol number fewer on a path's last vertex). */
RF_FN_HOT RfMaterial material_at_vertex(const RfSceneView* sc, RfSurface s, RfSampler* smp, uint dim, float* u_lobe) {
  const int type = sc->materials[s.material].type;
  *u_lobe = type == RF_MAT_BLEND || type == RF_MAT_TWO_FACED ? sampler_get(smp, dim) : -1.0f;
  return material_at(sc, s, u_lobe);
}
RF_FN_HOT float lobe_number(RfSampler* smp, uint dim, float u_lobe) {
  return u_lobe >= 0.0f ? u_lobe : sampler_get(smp, dim);
}

/* The material as the side of the surface that was hit sees it: one-sided BSDFs absorb on
   their back (Mitsuba's convention), where an opacity mask still lets light pass. Returns 0
   when nothing scatters there. */
RF_FN int material_facing(RfMaterial* m, RfSurface s) {
  if (s.front || (m->flags & RF_BSDF_TWO_SIDED) != 0u) return 1;
  if ((m->flags & RF_BSDF_NULL) == 0u) return 0;
  m->type = RF_MAT_NONE;
  m->flags &= ~RF_BSDF_SMOOTH;
  return 1;
}

/* The normal of the shading frame a material is evaluated in. Diffuse and mirror surfaces are
   two-sided: the frame faces the arriving ray. A dielectric must know which side is inside:
   its frame keeps the mesh's front (outward) side, so wo.z < 0 means the ray is in the glass. */
RF_FN float3 bsdf_frame_normal(const RfMaterial* m, RfSurface s) {
  return (m->flags & RF_BSDF_ORIENTED) != 0u ? s.ns_front : s.ns;
}

/* The shading frame. Anisotropic roughness needs the tangent: along dp/du (surface_dp_duv:
   the triangle's first edge on a mesh without texture coordinates, as in Mitsuba), else the
   frame of the front normal; seen from the back the normal flips and the tangents stay. */
RF_FN RfFrame bsdf_frame(const RfSceneView* sc, const RfMaterial* m, RfSurface s) {
  if (m->alpha_u == m->alpha_v) return frame_from_normal(bsdf_frame_normal(m, s));
  float3 n = s.ns_front;
  RfFrame f = frame_from_normal(n);
  float3 dpdu, dpdv;
  surface_dp_duv(sc, s, &dpdu, &dpdv);
  float3 t = dpdu - n * dot(n, dpdu);
  float tl = dot(t, t);
  if (tl > 1e-20f) {
    f.s = t * (1.0f / sqrt(tl));
    f.t = cross(n, f.s);
  }
  if (dot(bsdf_frame_normal(m, s), n) < 0.0f) f.n = -n;
  return f;
}

/* The shading of a material at a surface point seen from direction wo (world, pointing away):
   bsdf_frame(), or for a bump- or normal-mapped material the perturbed frame (rf_bump.h) from
   Mitsuba's unperturbed one (M.1). */
RF_FN_HOT RfShading bsdf_shading(const RfSceneView* sc, const RfMaterial* m, RfSurface s, float3 wo) {
  if ((m->flags & RF_BSDF_MAPPED) == 0u) return shading_unmapped(bsdf_frame(sc, m, s));
  float3 dpdu, dpdv;
  surface_dp_duv(sc, s, &dpdu, &dpdv);
  RfFrame u;
  u.n = s.ns_front;
  u.s = dpdu - u.n * dot(u.n, dpdu);
  float l2 = dot(u.s, u.s);
  u.s = l2 > 0.0f ? u.s * (1.0f / sqrt(l2)) : frame_from_normal(u.n).s;
  u.t = cross(u.n, u.s);
  float3 ng_front = s.front ? s.ng : -s.ng;
  return map_shading(sc->textures, sc->data, m, surface_uv(sc, s), u, dpdu, dpdv, ng_front, !s.front,
                     (m->flags & RF_BSDF_ORIENTED) != 0u, wo);
}

/* Offsets a ray origin off the surface, to the side of direction d. */
RF_FN_HOT float3 offset_origin(float3 p, float3 ng, float3 d, float eps) {
  float scale = eps * (1.0f + maxf(fabs(p.x), maxf(fabs(p.y), fabs(p.z))));
  return p + ng * (dot(d, ng) > 0.0f ? scale : -scale);
}

/* A camera path between its ray queries: the stages of pt_radiance(), which the native device
   runs over a batch of paths at a time, with the batch's queries between them as Embree packets
   (device/native_backend.cpp). The running ratios S and T are those of docs/estimators.md,
   section "IBPT". */
typedef struct {
  float3 L, beta;
  float3 o, d;        /* the ray to trace next */
  float3 dir_cam;     /* the camera ray's direction */
  int depth;          /* segments traced so far */
  int alive;          /* 0: the path is over and L final */
  int prev_delta;     /* the camera vertex counts as specular: no NEE from the pinhole */
  float prev_pdf;     /* solid-angle pdf (delta: lobe probability) of the last direction sampled */
  float T_prev;       /* IBPT: T_j of the vertex the ray left */
  float cos_prev_out; /* |cos| of the last sampled direction at its vertex's geometric normal */
  float S;            /* IBPT: S_j of the current vertex */
  int shadow;         /* 1: a light sample waits for its shadow ray (pt_path_shadow) */
  float3 shadow_o, shadow_d;
  float shadow_len;
  float3 shadow_L; /* what the light sample adds to L when the shadow ray is unblocked */
} RfPtPath;

/* A path whose first ray leaves the lens at o in direction d. */
RF_FN RfPtPath pt_path_begin(float3 o, float3 d) {
  RfPtPath p;
  p.L = f3_splat(0.0f);
  p.beta = f3_splat(1.0f);
  p.o = o;
  p.d = d;
  p.dir_cam = d;
  p.depth = 0;
  p.alive = 1;
  p.prev_delta = 1;
  p.prev_pdf = 0.0f;
  p.T_prev = 0.0f;
  p.cos_prev_out = 1.0f;
  p.S = 0.0f;
  p.shadow = 0;
  return p;
}

/* The segment of the query for the path's next ray: the camera sees what lies between its
   clip planes (through hidden emitters, pt_path_skips_emitters); later rays see everything. */
RF_FN float2 pt_path_segment(const RfCamera* cam, const RfPtPath* p) {
  return p->depth == 0 ? camera_clip(cam, p->d) : make_float2(0.0f, RF_INF);
}
RF_FN int pt_path_skips_emitters(const RfPtPath* p, int hide_emitters) { return p->depth == 0 && hide_emitters; }

/* The stage at the hit h of the path's ray: emission found there, a light sample (left for its
   shadow ray in p->shadow) and the next ray by BSDF sampling, or the path's end.
   with_lt = 0: path tracing, BSDF sampling and NEE combined by the power heuristic.
   with_lt = 1: the camera pass of IBPT: the same two strategies, each weighted also against
   the light path that would connect the path's first vertex to the camera (the third
   strategy, traced by rf_lt.h); `cam` is only read for them. */
RF_FN void pt_path_vertex(const RfSceneView* sc, const RfCamera* cam, RfHit h, RfPtPath* p, RfSampler* smp,
                          int max_depth, int rr_depth, int with_lt, int hide_emitters, int only) {
  const int depth = p->depth;
  const float3 d = p->d;
  p->alive = 0; /* until the path continues below */
  p->shadow = 0;
  if (h.tri < 0 && depth == 0 && hide_emitters) return;
  if (h.tri < 0) {
    /* The environment, found by BSDF sampling (or seen directly): weighted against NEE and,
       in IBPT, against the light path from the environment's disk (docs/estimators.md). */
    float pl;
    float3 Le = env_emission(sc, d, &pl);
    if (!f3_is_zero(Le) && strategy_kept(only, depth + 1, RF_STRATEGY_EMISSION)) {
      float w = 1.0f;
      if (depth == 0) {
        if (with_lt) w = mis_power(camera_pdf_dir(cam, dot(p->dir_cam, f4_xyz(cam->w))), pl);
      } else {
        float pb_pa = p->prev_delta ? 0.0f : pl / p->prev_pdf;
        float pc_pa = with_lt ? pl * (p->cos_prev_out / (RF_PI * sqr(sc->lights[sc->env_light].spot_axis.w))) *
                                    p->T_prev / p->prev_pdf
                              : 0.0f;
        w = 1.0f / (1.0f + pb_pa * pb_pa + pc_pa * pc_pa);
      }
      p->L += p->beta * Le * w;
    }
    return;
  }
  RfSurface surf = surface_at(sc, h, p->o, d);
  uint dim = RF_PT_FIRST_DIM + RF_PT_DIMS_PER_BOUNCE * (uint)depth;
  float u_lobe;
  RfMaterial m = material_at_vertex(sc, surf, smp, dim + 3u, &u_lobe);
  float t2 = h.t * h.t;
  /* the back of a one-sided surface neither emits nor scatters (but for an opacity mask) */
  if (!material_facing(&m, surf)) return;
  int delta = bsdf_is_delta(m);
  float cos_in = fabs(dot(d, surf.ng));
  /* area pdf with which the camera side reached this vertex (x_(depth+1)) */
  float r_area =
      depth == 0 ? camera_pdf_dir(cam, dot(p->dir_cam, f4_xyz(cam->w))) * cos_in / t2 : p->prev_pdf * cos_in / t2;

  /* Emission found by BSDF sampling (or seen directly), weighted against NEE (and LT). */
  if (surf.light >= 0 && surf.front && strategy_kept(only, depth + 1, RF_STRATEGY_EMISSION)) {
    float3 Le = light_emitted(sc, surf.light, surf.tri, surf.b1, surf.b2);
    float pl = light_pdf_area(sc, surf.light);
    float w = 1.0f;
    if (depth == 0) {
      if (with_lt) w = mis_power(r_area, pl);
    } else {
      float pb_pa = p->prev_delta ? 0.0f : pl / r_area;
      float pc_pa = 0.0f;
      if (with_lt) {
        float p_dir_l = dot(surf.ng, -d) * RF_INV_PI * p->cos_prev_out / t2;
        pc_pa = pl * p_dir_l * p->T_prev / r_area;
      }
      w = 1.0f / (1.0f + pb_pa * pb_pa + pc_pa * pc_pa);
    }
    p->L += p->beta * Le * w;
  }
  if (depth + 1 >= max_depth) return;

  /* S_j for this vertex; a specular first vertex cannot be connected to the camera */
  if (with_lt) p->S = depth == 0 ? (delta ? 0.0f : 1.0f / r_area) : p->T_prev / r_area;
  RfShading sh = bsdf_shading(sc, &m, surf, -d);
  RfFrame fr = sh.f;
  float3 wo = frame_to_local(fr, -d);

  /* Next-event estimation: one point on one emitter; its contribution waits for the shadow
     ray (pt_path_shadow). */
  if (!delta && sc->num_lights > 0 && strategy_kept(only, depth + 2, RF_STRATEGY_NEE)) {
    RfLightSample ls =
        light_sample(sc, sampler_get(smp, dim + 0u), sampler_get(smp, dim + 1u), sampler_get(smp, dim + 2u));
    float3 to = ls.p - surf.p;
    float dist2 = dot(to, to);
    float3 wi_w = to * (1.0f / sqrt(dist2));
    if (light_is_infinite(ls.flags)) {
      wi_w = -ls.n;
      dist2 = 1.0f; /* irradiance does not fall off with distance */
    }
    float cos_l = light_cos(ls, -wi_w);
    float cos_x = dot(wi_w, surf.ng);
    float3 wi = frame_to_local(fr, wi_w);
    /* behind the surface only through a transmitting lobe, on the same side for the geometric
       and the shading normal (no leaks through shading normals) */
    int behind = cos_x < 0.0f;
    int ok = behind ? ((m.flags & RF_BSDF_TRANSMISSION) != 0u && wi.z * wo.z < 0.0f) : wi.z * wo.z > 0.0f;
    cos_x = fabs(cos_x);
    if (cos_l > 0.0f && ok) {
      float3 f = bsdf_eval(&m, sc->data, wo, wi, RF_RADIANCE) * shading_factor(sh, wi_w);
      if (!f3_is_zero(f)) {
        float pdf_l = pdf_area_to_solid_angle(ls.pdf_area, dist2, cos_l);
        float3 org = offset_origin(surf.p, surf.ng, wi_w, sc->epsilon);
        float3 sdir = wi_w;
        float seg_len = RF_INF; /* a directional light: unblocked to infinity */
        if (!light_is_infinite(ls.flags)) {
          float3 tgt = light_is_delta(ls.flags) ? ls.p : offset_origin(ls.p, ls.n, -wi_w, sc->epsilon);
          float3 seg = tgt - org;
          seg_len = sqrt(dot(seg, seg));
          sdir = seg * (1.0f / seg_len);
        }
        float pa_pb = light_is_delta(ls.flags) ? 0.0f : bsdf_pdf(&m, sc->data, wo, wi) / pdf_l; /* no ray hits a point */
        float pc_pb = 0.0f;
        if (with_lt) {
          /* the light side's density toward wo (a mapped one: rf_bump.h, M.6) */
          float q = depth == 0
                        ? 1.0f
                        : (sh.mapped ? map_light_pdf(&m, sc->data, sh.map, wi_w, -d) : bsdf_pdf(&m, sc->data, wi, wo)) *
                              p->cos_prev_out / t2;
          pc_pb = light_emission_pdf(ls, cos_l) * cos_x / dist2 * p->S * q;
        }
        float w = 1.0f / (1.0f + pa_pb * pa_pb + pc_pb * pc_pb);
        p->shadow = 1;
        p->shadow_o = org;
        p->shadow_d = sdir;
        p->shadow_len = seg_len;
        p->shadow_L = p->beta * f * ls.radiance * (w / pdf_l);
      }
    }
  }

  /* Continue the path by sampling the BSDF. */
  RfBsdfSample bs = bsdf_sample(&m, sc->data, wo, lobe_number(smp, dim + 3u, u_lobe), sampler_get(smp, dim + 4u),
                                sampler_get(smp, dim + 5u), RF_RADIANCE);
  if (bs.pdf <= 0.0f || f3_is_zero(bs.weight)) return;
  float3 wi_w = frame_to_world(fr, bs.wi);
  /* reject samples that cross the geometric surface on the wrong side (shading normals) */
  int below = dot(wi_w, surf.ng) < 0.0f;
  if (below != bs.transmitted) return;
  if (sh.mapped && !bs.null_lobe) { /* a mask outside the map passes light unweighted */
    bs.weight = bs.weight * shading_factor(sh, wi_w);
    if (f3_is_zero(bs.weight)) return;
  }
  if (with_lt) {
    /* T_j = S_j q_j: q_j is the light side's pdf at this vertex toward the previous one. A
       first vertex that followed a delta lobe cannot be connected to the camera. */
    float q = 0.0f;
    if (depth == 0)
      q = bs.is_delta ? 0.0f : 1.0f;
    else if (sh.mapped)
      q = (bs.is_delta ? map_light_delta_prob(&m, sc->data, sh, wi_w, -d, bs.null_lobe)
                       : map_light_pdf(&m, sc->data, sh.map, wi_w, -d)) *
          p->cos_prev_out / t2;
    else
      q = (bs.is_delta ? bsdf_delta_lobe_prob(&m, sc->data, bs.wi, wo, bs.null_lobe)
                       : bsdf_pdf(&m, sc->data, bs.wi, wo)) *
          p->cos_prev_out / t2;
    p->T_prev = p->S * q;
  }
  float3 beta = p->beta * bs.weight;
  p->prev_delta = bs.is_delta;
  p->prev_pdf = bs.pdf; /* for a delta lobe, its probability */
  p->cos_prev_out = fabs(dot(wi_w, surf.ng));
  p->o = offset_origin(surf.p, surf.ng, wi_w, sc->epsilon);
  p->d = wi_w;

  /* Russian roulette, survival probability from the throughput (pbrt-v4 14.1.4). */
  if (depth + 1 >= rr_depth) {
    float q = fmax(0.0f, 1.0f - f3_max_component(beta));
    if (sampler_get(smp, dim + 6u) < q) return;
    beta = beta * (1.0f / (1.0f - q));
  }
  p->beta = beta;
  p->depth = depth + 1;
  p->alive = 1;
}

/* The path's next vertex is about to read its dimensions (all but the roulette's): on the
   host, a batch of paths computes their blocks in one loop before the vertex stage, where the
   blocks' latencies overlap (sampler_expect). */
RF_FN void pt_path_expect(const RfPtPath* p, RfSampler* smp) {
  sampler_expect(smp, RF_PT_FIRST_DIM + RF_PT_DIMS_PER_BOUNCE * (uint)p->depth, RF_PT_DIMS_PER_BOUNCE - 1u);
}

/* The light sample's shadow ray came back: blocked, or its contribution is added. */
RF_FN void pt_path_shadow(RfPtPath* p, int occluded) {
  if (p->shadow && !occluded) p->L += p->shadow_L;
  p->shadow = 0;
}

/* Radiance arriving at the camera along (o, d) for the sample `smp` (o on the lens): the stages
   above one after the other, each query at once. */
RF_FN float3 pt_radiance(const RfSceneView* sc, const RfCamera* cam, float3 o, float3 d, RfSampler* smp, int max_depth,
                         int rr_depth, int with_lt, int hide_emitters, int only) {
  RfPtPath p = pt_path_begin(o, d);
  if (max_depth <= 0) return p.L;
  while (p.alive) {
    float2 seg = pt_path_segment(cam, &p);
    RfHit h =
        p.depth == 0 ? camera_intersect(sc, p.o, p.d, seg.x, seg.y, hide_emitters) : scene_intersect(sc, p.o, p.d);
    pt_path_vertex(sc, cam, h, &p, smp, max_depth, rr_depth, with_lt, hide_emitters, only);
    if (p.shadow) pt_path_shadow(&p, scene_occluded(sc, p.shadow_o, p.shadow_d, p.shadow_len));
  }
  return p.L;
}

/* The camera ray through film position `pos` (pixels) and the pixel its record lands in: the
   position's pixel, the pixel's filter kernel the film position (rf_filter.h), dimensions 2-3
   the lens point. */
typedef struct {
  float3 o, d;
  uint px, py;
} RfCameraRay;
RF_FN RfCameraRay pt_camera_ray(const RfCamera* cam, float2 pos, RfSampler* smp) {
  RfCameraRay r;
  r.px = image_pixel(pos.x, cam->width);
  r.py = image_pixel(pos.y, cam->height);
  float fx = filter_camera_position(cam, pos.x, r.px, cam->width),
        fy = filter_camera_position(cam, pos.y, r.py, cam->height);
  r.o = camera_lens_point(cam, sampler_get(smp, 2u), sampler_get(smp, 3u));
  r.d = camera_ray_direction(cam, fx, fy, r.o);
  return r;
}
/* A camera path's record: its radiance in the ray's pixel, or empty. */
RF_FN float4 pt_record(float3 L, RfCameraRay r) { return f3_is_zero(L) ? record_empty() : record_make(L, r.px, r.py); }

/* The camera path through film position `pos` (pixels) to its record, one path at a time (the
   OpenCL kernels, Metropolis, the host reference; the native device runs the stages over a
   wavefront). Inlined into its callers so that the host compiler specializes pt_radiance for
   the path tracer's constant `only` = 0 (measured when the native device ran it: as one shared
   call pt was 9-13 % slower; with pt_radiance inlined too, its helpers were no longer inlined:
   9 %). */
RF_FN_HOT float4 pt_path_at(const RfSceneView* sc, const RfCamera* cam, float2 pos, RfSampler* smp, int max_depth,
                            int rr_depth, int with_lt, int hide_emitters, int only) {
  RfCameraRay r = pt_camera_ray(cam, pos, smp);
  float3 L = pt_radiance(sc, cam, r.o, r.d, smp, max_depth, rr_depth, with_lt, hide_emitters, only);
  return pt_record(L, r);
}

/* One camera sample from its index to its record (the body of kernels/rf_pt.cl, which tests
   call on the host): the image position is Sobol dimensions 0-1. */
RF_FN float4 pt_sample(const RfSceneView* sc, const RfCamera* cam, rf_u64 index, uint seed, int random_image,
                       int max_depth, int rr_depth, int with_lt, int hide_emitters) {
  RfSampler smp = scene_sampler(sc, index, seed, RF_PT_FIRST_DIM);
  float2 pos = image_position_of(&smp, random_image, cam->width, cam->height);
  return pt_path_at(sc, cam, pos, &smp, max_depth, rr_depth, with_lt, hide_emitters, 0);
}

#endif
