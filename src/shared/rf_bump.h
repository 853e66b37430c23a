/* rf_bump.h: bump and normal maps (Mitsuba 3.9.1's `bumpmap` and `normalmap`), which wrap a
 * BSDF and evaluate it in a perturbed shading frame (docs/materials.md, section M).
 *
 * The unperturbed frame is Mitsuba's: its normal the interpolated shading normal, its tangent
 * dp/du made orthogonal to it (M.1). The map gives a normal n in that frame's coordinates:
 * a normal map 2 rgb - 1 (M.2), a bump map the normal of the surface displaced by the heights
 * (M.3). Where n would face away from the camera-side direction (the path tracer's wo), its
 * tangential part is negated (Mitsuba's flip_invalid_normals, on by default). The nested BSDF
 * is evaluated in the frame around n, and its value toward the light-side direction w (the
 * path tracer's wi, Mitsuba's wo) is multiplied by
 *   - 0 where w is on different sides of the unperturbed and the perturbed frame, and
 *   - the shadowing term of Estevez et al. 2019 (Mitsuba's use_shadowing_function, on by
 *     default): G = 2 / (1 + sqrt(1 + a2 tan^2(w))), a2 = min(tan^2(n) / 8, 1), tan measured
 *     from the unperturbed normal (M.4).
 * The map is not reciprocal (neither is Mitsuba's): the frame depends on the camera side, the
 * factors on the light side. Light paths therefore sample it as described at map_light_sample
 * (M.6), so that every integrator converges to the path tracer's image.
 *
 * `twosided` outside the map mirrors the whole local frame on the back, the map's normal
 * with it; inside the map, the back sees the perturbed frame turned over (M.5).
 */
#ifndef RF_BUMP_H
#define RF_BUMP_H
#include "rf_bsdf.h"
#include "rf_texture.h"

/* What a map is at a surface point, before any direction is known. */
typedef struct {
  RfFrame b;    /* the coordinates the map works in: the unperturbed frame, mirrored on the back
                   when twosided is outside the map (M.5) */
  float3 n;     /* the map's normal in b's coordinates, unit, before flip_invalid_normals */
  float3 dpdu;  /* dp/du (world), for Mitsuba's bump tangent (M.3) */
  uint kind;    /* RF_MAP_BUMP or RF_MAP_NORMAL */
  uint flags;   /* RF_MAPF_* */
  int oriented; /* the nested BSDF knows inside from outside: its frame is never turned over */
} RfMap;

/* The frame a material is evaluated in, and what a map needs to weigh its directions. The
   frame of a mapped material depends on the direction toward the camera side (M.4): `state`
   says which of its forms this is (RF_MAP_FLIPPED, RF_MAP_TURNED). */
typedef struct {
  RfFrame f;    /* the nested BSDF's frame (world) */
  float3 n_u;   /* the unperturbed shading normal, on the side f.n was turned to */
  float alpha2; /* the shadowing term's a2 (M.4); 0 without a map */
  int mapped;
  int state;
  RfMap map;
} RfShading;

#define RF_MAP_FLIPPED 1
#define RF_MAP_TURNED 2

RF_FN RfShading shading_unmapped(RfFrame f) {
  RfShading sh;
  sh.f = f;
  sh.n_u = f.n;
  sh.alpha2 = 0.0f;
  sh.mapped = 0;
  sh.state = 0;
  sh.map.b = f;
  sh.map.n = make_float3(0.0f, 0.0f, 1.0f);
  sh.map.dpdu = f.s;
  sh.map.kind = RF_MAP_NONE;
  sh.map.flags = 0u;
  sh.map.oriented = 0;
  return sh;
}

/* tan^2 of the angle between a unit vector and a unit normal, from their cosine. */
RF_FN float tan2_from_cos(float c) {
  float c2 = c * c;
  return c2 > 0.0f ? maxf(0.0f, 1.0f - c2) / c2 : RF_INF;
}

/* (M.4) The factor on the nested BSDF's value toward the light-side direction w (world). */
RF_FN float shading_factor(RfShading sh, float3 w) {
  if (!sh.mapped) return 1.0f;
  float cu = dot(w, sh.n_u), cp = dot(w, sh.f.n);
  if (!(cu * cp > 0.0f)) return 0.0f;
  return 2.0f / (1.0f + sqrt(1.0f + sh.alpha2 * tan2_from_cos(cu)));
}

/* The map at a surface point (RF_BSDF_MAPPED).
 *   tex, data, m   the material and the scene's textures;
 *   uv             texture coordinates at the hit;
 *   u              the unperturbed frame (M.1) on the front side: s along dp/du, n the
 *                  shading normal;
 *   dpdu, dpdv     Mitsuba's surface derivatives (M.1);
 *   ng             the geometric normal on the front side;
 *   back           1: the hit is on the back of the surface;
 *   oriented       1: the BSDF knows inside from outside (RF_BSDF_ORIENTED). */
RF_FN RfMap map_at(RF_GLOBAL const RfTexture* tex, RF_GLOBAL const float* data, const RfMaterial* m, float2 uv,
                   RfFrame u, float3 dpdu, float3 dpdv, float3 ng, int back, int oriented) {
  RfMap mp;
  mp.b = u;
  if ((m->map_flags & RF_MAPF_MIRRORED) != 0u && back) mp.b.n = -u.n;
  float3 n;
  if (m->map == RF_MAP_NORMAL) {
    n = texture_eval(tex, data, m->map_texture, uv) * 2.0f - f3_splat(1.0f); /* (M.2) */
  } else {
    /* (M.3) the displaced surface's derivatives and normal (world), then in u's coordinates */
    float2 g = texture_grad1(tex, data, m->map_texture, uv);
    float3 du = dpdu + u.n * (g.x * m->map_scale - dot(u.n, dpdu));
    float3 dv = dpdv + u.n * (g.y * m->map_scale - dot(u.n, dpdv));
    float3 nw = cross(du, dv);
    float l2 = dot(nw, nw);
    nw = l2 > 0.0f ? nw * (1.0f / sqrt(l2)) : u.n;
    if (dot(ng, nw) < 0.0f) nw = -nw;
    n = frame_to_local(u, nw);
  }
  float nl2 = dot(n, n);
  mp.n = nl2 > 0.0f ? n * (1.0f / sqrt(nl2)) : make_float3(0.0f, 0.0f, 1.0f);
  mp.dpdu = dpdu;
  mp.kind = (uint)m->map;
  mp.flags = m->map_flags;
  mp.oriented = oriented;
  return mp;
}

/* The map's shading in one of its forms: `flipped` with the normal's tangential part negated
   (flip_invalid_normals), `turned` with the frame turned over (the back of a BSDF that does
   not know inside from outside). */
RF_FN RfShading map_shading_in(RfMap mp, int flipped, int turned) {
  float3 n = flipped ? make_float3(-mp.n.x, -mp.n.y, mp.n.z) : mp.n;
  float3 s;
  if (mp.kind == RF_MAP_NORMAL) {
    s = make_float3(1.0f, 0.0f, 0.0f) - n * n.x;
  } else {
    /* Mitsuba 3.9.1 orthogonalizes the world dp/du against the local normal; only anisotropic
       BSDFs see the tangent, and they see it as Mitsuba does */
    s = mp.dpdu - n * dot(n, mp.dpdu);
  }
  float sl2 = dot(s, s);
  s = sl2 > 0.0f ? s * (1.0f / sqrt(sl2)) : frame_from_normal(n).s;
  RfShading sh;
  sh.f.n = frame_to_world(mp.b, n);
  sh.f.s = frame_to_world(mp.b, s);
  sh.f.t = frame_to_world(mp.b, cross(n, s));
  sh.n_u = mp.b.n;
  sh.alpha2 = (mp.flags & RF_MAPF_NO_SHADOWING) != 0u ? 0.0f : minf(0.125f * tan2_from_cos(n.z), 1.0f);
  sh.mapped = 1;
  sh.state = (flipped ? RF_MAP_FLIPPED : 0) | (turned ? RF_MAP_TURNED : 0);
  sh.map = mp;
  if (turned) {
    sh.f.n = -sh.f.n;
    sh.n_u = -sh.n_u;
  }
  return sh;
}

/* The map's shading for the camera-side direction w (world, pointing away from the surface:
   the path tracer's wo): the normal flipped where it would face away from w (M.4), the frame
   turned toward w where the BSDF does not know its sides. */
RF_FN RfShading map_shading_for(RfMap mp, float3 w) {
  float3 wl = frame_to_local(mp.b, w);
  int flipped = (mp.flags & RF_MAPF_KEEP_INVALID) == 0u && wl.z * dot(wl, mp.n) <= 0.0f;
  RfShading sh = map_shading_in(mp, flipped, 0);
  return (!mp.oriented && dot(sh.f.n, w) < 0.0f) ? map_shading_in(mp, flipped, 1) : sh;
}

RF_FN RfShading map_shading(RF_GLOBAL const RfTexture* tex, RF_GLOBAL const float* data, const RfMaterial* m, float2 uv,
                            RfFrame u, float3 dpdu, float3 dpdv, float3 ng, int back, int oriented, float3 wo) {
  return map_shading_for(map_at(tex, data, m, uv, u, dpdu, dpdv, ng, back, oriented), wo);
}

/* ---- the light side (M.6) ----
 * A mapped BSDF is the path tracer's: f(wc, wl) = f_nested(F(wc); wc, wl) G(wl), its frame F a
 * function of the camera-side direction wc. A light path arrives from wl and must choose wc
 * before it knows F(wc). It samples the nested BSDF in one of the forms wc can give, the
 * unflipped and the flipped normal with probability 1/2 each (one form where the map keeps
 * invalid normals), and weighs the sample by the exact f(wc, wl) over the mixture's density:
 * unbiased wherever some form can reach wc. A delta lobe reaches one direction per form: the
 * sample counts only where wc's own form (its flip) is the one sampled. */

/* The forms a light path samples: their number, and form k for light-side direction wl. */
RF_FN int map_light_forms(RfMap mp) { return (mp.flags & RF_MAPF_KEEP_INVALID) != 0u ? 1 : 2; }
RF_FN RfShading map_light_form(RfMap mp, int k, float3 wl) {
  RfShading sh = map_shading_in(mp, k, 0);
  return (!mp.oriented && dot(sh.f.n, wl) < 0.0f) ? map_shading_in(mp, k, 1) : sh;
}

/* The density with which a light path arriving from wl samples the non-delta lobes toward wc
   (both world). */
RF_FN float map_light_pdf(const RfMaterial* m, RF_GLOBAL const float* data, RfMap mp, float3 wl, float3 wc) {
  int forms = map_light_forms(mp);
  float p = 0.0f;
  for (int k = 0; k < forms; ++k) {
    RfShading sh = map_light_form(mp, k, wl);
    p += bsdf_pdf(m, data, frame_to_local(sh.f, wl), frame_to_local(sh.f, wc));
  }
  return p / (float)forms;
}

/* The probability with which a light path arriving from wl chooses the delta lobe toward wc,
   wc's form being sh (map_shading_for(wc)). */
RF_FN float map_light_delta_prob(const RfMaterial* m, RF_GLOBAL const float* data, RfShading sh, float3 wl, float3 wc,
                                 int null_lobe) {
  float p = bsdf_delta_lobe_prob(m, data, frame_to_local(sh.f, wl), frame_to_local(sh.f, wc), null_lobe);
  return null_lobe ? p : p / (float)map_light_forms(sh.map);
}

/* A light path's sample at a mapped surface, arriving from wl (world): wi is world here, the
   weight f(wc, wl) |cos| / pdf with the map's factor; `at` is wc's own form, in which the camera
   side would have sampled wl. */
typedef struct {
  RfBsdfSample bs;
  RfShading at;
} RfMapSample;

RF_FN RfMapSample map_light_sample(const RfMaterial* m, RF_GLOBAL const float* data, RfMap mp, float3 wl, float u_lobe,
                                   float u1, float u2) {
  RfMapSample r;
  int forms = map_light_forms(mp);
  int k = 0;
  if (forms == 2) {
    k = u1 < 0.5f;
    u1 = k ? 2.0f * u1 : 2.0f * u1 - 1.0f;
  }
  RfShading sk = map_light_form(mp, k, wl);
  float3 wl_k = frame_to_local(sk.f, wl);
  RfBsdfSample bs = bsdf_sample(m, data, wl_k, u_lobe, u1, u2, RF_IMPORTANCE);
  float3 wc = frame_to_world(sk.f, bs.wi);
  bs.wi = wc;
  r.at = sk;
  if (bs.pdf <= 0.0f || bs.null_lobe) {
    r.bs = bs; /* a mask outside the map: straight through, unweighted, whatever the form */
    return r;
  }
  RfShading sc = map_shading_for(mp, wc);
  r.at = sc;
  if (bs.is_delta) {
    /* the delta direction of form k counts where k is wc's own form. The turn may differ (a
       thin sheet's transmission leaves on the other side): a BSDF that does not know its
       sides has the same value in both turns, and so has the factor */
    if ((sc.state & RF_MAP_FLIPPED) != (sk.state & RF_MAP_FLIPPED)) bs.weight = f3_splat(0.0f);
    bs.weight = bs.weight * (shading_factor(sk, wl) * (float)forms);
    bs.pdf = bs.pdf / (float)forms;
    r.bs = bs;
    return r;
  }
  float3 wl_c = frame_to_local(sc.f, wl), wc_c = frame_to_local(sc.f, wc);
  float3 f = bsdf_eval(m, data, wl_c, wc_c, RF_IMPORTANCE) * shading_factor(sc, wl);
  bs.pdf = map_light_pdf(m, data, mp, wl, wc);
  bs.weight = bs.pdf > 0.0f ? f * (1.0f / bs.pdf) : f3_splat(0.0f);
  r.bs = bs;
  return r;
}

#endif
