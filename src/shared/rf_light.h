/* rf_light.h: emitters, chosen in proportion to their power: triangles with uniform radiance
   on their front side (power pi x area x luminance), and point lights (4 pi x luminance of the
   intensity), whose position is a delta: no BSDF-sampled ray can hit them. */
#ifndef RF_LIGHT_H
#define RF_LIGHT_H
#include "rf_sampling.h"
#include "rf_scene_view.h"
#include "rf_texture.h"

typedef struct {
  float3 p;                    /* point on the emitter */
  float3 n;                    /* its geometric (front) normal (zero for a point light) */
  float3 radiance;             /* emitted radiance toward the front (a point light: its intensity) */
  float pdf_area;              /* selection probability / area (a point light: the selection probability) */
  uint flags;                  /* light_flags() of its type: at infinity (directional, the
                                  environment), n is the direction of travel and p a point on the
                                  disk that light paths start from; the environment's pdf_area is
                                  per solid angle */
  float4 spot_axis, spot_beam; /* the cone of a point or spot light; a directional light's
                                  bounding sphere (RfLight) */
} RfLightSample;

/* What an emitter of type `type` (RF_LIGHT_*) is, as RF_LIGHT_* flags (rf_types.h): the one
   place that says it; the integrators ask these, never the type. */
RF_FN uint light_flags(int type, int texture) {
  uint f = texture >= 0 ? RF_LIGHT_TEXTURED : 0u;
  switch (type) {
    case RF_LIGHT_POINT:
      return f | RF_LIGHT_DELTA_POSITION;
    case RF_LIGHT_DIRECTIONAL:
      return f | RF_LIGHT_DELTA_DIRECTION | RF_LIGHT_INFINITE;
    case RF_LIGHT_ENV:
      return f | RF_LIGHT_INFINITE;
    default:
      return f;
  }
}
/* No ray can meet it (a point, a spot, a direction of travel): strategies that hit it do not exist. */
RF_FN int light_is_delta(uint flags) { return (flags & (RF_LIGHT_DELTA_POSITION | RF_LIGHT_DELTA_DIRECTION)) != 0u; }
/* At infinity (directional, environment): light paths start on the disk of the scene's bounding sphere. */
RF_FN int light_is_infinite(uint flags) { return (flags & RF_LIGHT_INFINITE) != 0u; }
/* The environment: at infinity and not a delta, its density per solid angle. */
RF_FN int light_is_env(uint flags) { return light_is_infinite(flags) && !light_is_delta(flags); }

RF_FN float3 tri_geometric_normal(RfTriangle t) { return f3_normalize(cross(f4_xyz(t.e1), f4_xyz(t.e2))); }

/* A point on the disk of the scene's bounding sphere (xyz: centre, w: radius) facing the
   direction of travel `dir`, where light paths from infinity start. */
RF_FN float3 light_disk_point(float4 sphere, float3 dir, float u1, float u2) {
  float R = sphere.w;
  RfFrame f = frame_from_normal(dir);
  float2 dsk = sample_concentric_disk(u1, u2);
  return f4_xyz(sphere) - dir * (1.01f * R) + frame_to_world(f, make_float3(dsk.x * R, dsk.y * R, 0.0f));
}

/* The environment: a direction by the map (u1, u2); its start point on the disk is chosen by
   the light path itself. */
RF_FN RfLightSample light_sample_env(const RfSceneView* sc, RF_GLOBAL const RfLight* lp, RfLightSample ls, float u1,
                                     float u2) {
  RfLight l = *lp;
  float pdf;
  float3 w = env_sample_dir(sc->data, l, u1, u2, &pdf);
  ls.radiance = env_radiance(sc->textures, sc->data, l, w);
  ls.n = -w;
  ls.p = f4_xyz(l.spot_axis) + w * (2.0f * l.spot_axis.w);
  ls.pdf_area = l.pdf_select * pdf;
  /* A direction of no density (a pole of the map, where sin(theta) = 0, or past the last
     cell of mass where the CDF's float sum ends below u) has measure zero: it is a sample
     of nothing, radiance 0 at density 1, never radiance / 0 (which made the NaN records of
     Mitsuba's sensor_thinlens.xml: 2 of 11 M). */
  if (!(ls.pdf_area > 0.0f)) {
    ls.radiance = make_float3(0.0f, 0.0f, 0.0f);
    ls.pdf_area = 1.0f;
  }
  return ls;
}
/* A directional light: a point on the disk its light crosses (u1, u2). */
RF_FN RfLightSample light_sample_directional(RF_GLOBAL const RfLight* lp, RfLightSample ls, float u1, float u2) {
  float3 dir = f4_xyz(lp->position);
  ls.p = light_disk_point(lp->spot_axis, dir, u1, u2);
  ls.n = dir;
  ls.pdf_area = lp->pdf_select;
  return ls;
}
/* A point or spot light: its position. */
RF_FN RfLightSample light_sample_point(RF_GLOBAL const RfLight* lp, RfLightSample ls) {
  ls.p = f4_xyz(lp->position);
  ls.n = make_float3(0.0f, 0.0f, 0.0f);
  ls.pdf_area = lp->pdf_select;
  return ls;
}
/* An area emitter: a point uniform on its triangle (u1, u2). */
RF_FN RfLightSample light_sample_area(const RfSceneView* sc, RF_GLOBAL const RfLight* lp, RfLightSample ls, float u1,
                                      float u2) {
  int tri = lp->tri;
  RfTriangle t = sc->tris[tri];
  float2 b = sample_triangle_barycentrics(u1, u2);
  ls.p = f4_xyz(t.v0) + f4_xyz(t.e1) * b.x + f4_xyz(t.e2) * b.y;
  /* the unit normal from the emitter's area (|e1 x e2| / 2): a division for normalize()'s
     square root and division */
  ls.n = cross(f4_xyz(t.e1), f4_xyz(t.e2)) * (0.5f / lp->area);
  ls.pdf_area = lp->pdf_select / lp->area;
  int tex = lp->texture;
  if (tex >= 0) ls.radiance = ls.radiance * texture_eval(sc->textures, sc->data, tex, tri_uv(sc, tri, b.x, b.y));
  return ls;
}
/* One emitter by power, then a point on it (u1, u2): the dispatcher over the light types. */
RF_FN_HOT RfLightSample light_sample(const RfSceneView* sc, float u_select, float u1, float u2) {
  RfLightSample ls;
  int li = sample_cdf(&sc->lights[0].cdf, (int)(sizeof(RfLight) / sizeof(float)), sc->num_lights, u_select);
  /* fields read one by one: the environment's part of the struct is only read for it */
  RF_GLOBAL const RfLight* lp = sc->lights + li;
  ls.radiance = f4_xyz(lp->radiance);
  ls.spot_axis = lp->spot_axis;
  ls.spot_beam = lp->spot_beam;
  const int type = lp->type;
  ls.flags = light_flags(type, lp->texture);
  switch (type) {
    case RF_LIGHT_ENV:
      return light_sample_env(sc, lp, ls, u1, u2);
    case RF_LIGHT_DIRECTIONAL:
      return light_sample_directional(lp, ls, u1, u2);
    case RF_LIGHT_POINT:
      return light_sample_point(lp, ls);
    default:
      RF_CHECK(type == RF_LIGHT_AREA && lp->tri >= 0);
      return light_sample_area(sc, lp, ls, u1, u2);
  }
}
/* The radiance an area emitter `li` sends from barycentrics (b1, b2) of triangle `tri`
   toward its front side. */
RF_FN float3 light_emitted(const RfSceneView* sc, int li, int tri, float b1, float b2) {
  RF_GLOBAL const RfLight* lp = sc->lights + li;
  float3 le = f4_xyz(lp->radiance);
  int tex = lp->texture;
  if (tex >= 0) le = le * texture_eval(sc->textures, sc->data, tex, tri_uv(sc, tri, b1, b2));
  return le;
}

/* The environment's radiance toward the scene from world direction w (pointing away from the
   scene), and through `pdf` the density with which light_sample() picks w (selection
   included). Zero without an environment. */
RF_FN float3 env_emission(const RfSceneView* sc, float3 w, float* pdf) {
  *pdf = 0.0f;
  if (sc->env_light < 0) return f3_splat(0.0f);
  RfLight l = sc->lights[sc->env_light];
  *pdf = l.pdf_select * env_pdf(sc->data, l, w);
  return env_radiance(sc->textures, sc->data, l, w);
}

/* Mitsuba's spot falloff: 1 inside the beam width, falling linearly in angle to 0 at the
   cutoff; a point light's cone is the whole sphere. */
RF_FN float spot_falloff(float4 axis, float4 beam, float3 w) {
  float c = dot(w, f4_xyz(axis));
  if (axis.w <= -1.0f) return 1.0f;
  if (c <= axis.w) return 0.0f;
  if (c >= beam.x) return 1.0f;
  return (beam.y - acos(clamp(c, -1.0f, 1.0f))) * beam.z;
}

/* The factor toward direction w (unit, leaving the emitter) that weights emission and the
   geometry term: the front cosine for a triangle, the spot falloff for a point or spot light. */
RF_FN_HOT float light_cos(RfLightSample ls, float3 w) {
  if (light_is_infinite(ls.flags)) return 1.0f;
  return light_is_delta(ls.flags) ? spot_falloff(ls.spot_axis, ls.spot_beam, w) : dot(ls.n, w);
}

/* Solid-angle pdf with which a light path leaves the emitter in a direction whose factor
   (light_cos) is cos_l: cosine-weighted for triangles, uniform in the cone of a point or spot. */
RF_FN float light_emission_pdf(RfLightSample ls, float cos_l) {
  /* directional and environment: the start point is uniform on the disk, a projected-area
     density */
  if (light_is_infinite(ls.flags)) return 1.0f / (RF_PI * ls.spot_axis.w * ls.spot_axis.w);
  if (!light_is_delta(ls.flags)) return cos_l * RF_INV_PI;
  return cos_l > 0.0f ? 1.0f / (2.0f * RF_PI * (1.0f - ls.spot_axis.w)) : 0.0f;
}

/* A direction uniform in the cone of a point or spot light. */
RF_FN float3 light_sample_cone(RfLightSample ls, float u1, float u2) {
  float z = 1.0f - u1 * (1.0f - ls.spot_axis.w);
  float r = sqrt(maxf(0.0f, 1.0f - z * z));
  float c;
  float s = sincos_f(2.0f * RF_PI * u2, &c);
  RfFrame f = frame_from_normal(f4_xyz(ls.spot_axis));
  return frame_to_world(f, make_float3(r * c, r * s, z));
}

/* Area-measure pdf of choosing point on emitter `li` by light_sample(). */
RF_FN float light_pdf_area(const RfSceneView* sc, int li) { return sc->lights[li].pdf_select / sc->lights[li].area; }

/* Converts an area-measure pdf at a point seen at distance^2 `dist2` under cosine `cos_l`
   to solid angle at the viewer. */
RF_FN float pdf_area_to_solid_angle(float pdf_area, float dist2, float cos_l) {
  return cos_l > 0.0f ? pdf_area * dist2 / cos_l : 0.0f;
}

#endif
