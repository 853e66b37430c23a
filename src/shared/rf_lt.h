/* rf_lt.h: light paths (light tracing, and the light pass of IBPT), one bounce per call so
 * that the records of bounce k move to the host while bounce k+1 computes (the paper's
 * figure 4 schedule).
 *
 * A light path starts on an emitter (chosen by power, point uniform by area, direction
 * cosine-weighted) and at every vertex that is not a delta lobe it connects to the pinhole:
 * one record per path per bounce at most, none when the connection leaves the image or is
 * blocked. Records carry the contribution with the camera importance normalized over the
 * whole image (rf_camera.h), so the film's W H / N (N = light paths) gives pixel radiance.
 * With `mis` the record is weighted against the camera-side strategies of IBPT.
 *
 * Dimensions: 0 emitter, 1-2 point, 3-4 direction, 5-6 lens point, 7 the filter's pixel
 * choice (rf_filter.h); then 7 per vertex n >= 1 from RF_LT_FIRST_BOUNCE_DIM: lobe, direction
 * (2), Russian roulette, lens point (2), pixel choice.
 *
 * With hide_emitters the camera sees through area emitters (and not the environment): an
 * emitter is not connected to the camera, nor a vertex on one, and emitters do not block a
 * connection.
 */
#ifndef RF_LT_H
#define RF_LT_H
#include "rf_camera.h"
#include "rf_pt.h"
#include "rf_record.h"

#define RF_LT_LENS_DIM 5u   /* 5-6: the lens point of the emitter's connection */
#define RF_LT_FILTER_DIM 7u /* its pixel choice */
#define RF_LT_FIRST_BOUNCE_DIM 8u
#define RF_LT_DIMS_PER_BOUNCE 7u /* lobe, direction (2), roulette, lens point (2), pixel choice */
/* Light paths use their own scramble so that they do not replay the camera paths' points. */
#define RF_LT_SEED_SALT 0x4c54u

/* Veach's correction for shading normals in importance transport (thesis 5.3.6): the adjoint
   BSDF with wl toward the light side and wout the scattered direction. */
RF_FN float shading_correction(float3 wl, float3 wout, float3 ng, float3 ns) {
  float den = fabs(dot(wl, ng)) * fabs(dot(wout, ns));
  return den > 0.0f ? fabs(dot(wl, ns)) * fabs(dot(wout, ng)) / den : 0.0f;
}

/* The seed of a render's light paths' samplers, from the render's seed. */
RF_FN uint lt_sampler_seed(uint seed) { return seed ^ RF_LT_SEED_SALT; }
/* The sampler of light path `index`. */
RF_FN RfSampler lt_sampler(const RfSceneView* sc, rf_u64 index, uint seed) {
  return scene_sampler(sc, index, lt_sampler_seed(seed), 0u);
}

/* A light path's start, or its next vertex, is about to read its dimensions, in an order of
   its own: on the host, the block that holds them is computed now (sampler_expect; a batch of
   paths computes its blocks in one loop, where their latencies overlap). */
RF_FN void lt_start_expect(RfSampler* smp) { sampler_expect(smp, 0u, RF_LT_FIRST_BOUNCE_DIM); }
RF_FN void lt_vertex_expect(const RfLightPath* st, RfSampler* smp) {
  sampler_expect(smp, RF_LT_FIRST_BOUNCE_DIM + RF_LT_DIMS_PER_BOUNCE * (uint)st->depth, RF_LT_DIMS_PER_BOUNCE);
}

/* A vertex's connection to the camera, waiting for its visibility ray: the segment (tmin,
   tmax) along d from o, and the record it gives when nothing blocks it
   (lt_connection_record). Emitters hidden from the camera do not block it. */
typedef struct {
  int pending;
  float3 o, d;
  float tmin, tmax;
  float4 rec;
} RfLtConnection;

/* A pending connection, and none (pending 0, its fields all set, none of them read). */
RF_FN RfLtConnection lt_connection(float3 o, float3 d, float tmin, float tmax, float4 rec) {
  RfLtConnection c;
  c.pending = 1;
  c.o = o;
  c.d = d;
  c.tmin = tmin;
  c.tmax = tmax;
  c.rec = rec;
  return c;
}
RF_FN RfLtConnection lt_connection_none(void) {
  RfLtConnection c = lt_connection(f3_splat(0.0f), f3_splat(0.0f), 0.0f, 0.0f, record_empty());
  c.pending = 0;
  return c;
}

/* The record of a connection whose visibility ray came back: blocked or not. */
RF_FN float4 lt_connection_record(const RfLtConnection* conn, int occluded) {
  return conn->pending && !occluded ? conn->rec : record_empty();
}
/* The same, its visibility ray traced at once. */
RF_FN float4 lt_connection_traced(const RfSceneView* sc, const RfLtConnection* conn, int hide_emitters) {
  return lt_connection_record(
      conn, conn->pending && camera_occluded(sc, conn->o, conn->d, conn->tmin, conn->tmax, hide_emitters));
}

/* Starts a light path from the samples of `smp`, its emitter point's connection to the camera
   left in *conn (the native device traces a batch's connections as packets). `only` keeps one
   strategy of one length (rf_pt.h, RF_ONLY). Both connections happen only where emitters are
   not hidden, so the connection's query passes through them exactly when it should. */
RF_FN void lt_start_vertex(const RfSceneView* sc, const RfCamera* cam, RfSampler* smp_in, int mis, int max_depth,
                           int hide_emitters, int only, RfLightPath* st, RfLtConnection* conn) {
  RfSampler smp = *smp_in;
  *conn = lt_connection_none();
  st->index = smp.index;
  st->depth = 0;
  st->alive = 0;
  st->o = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  st->d = st->o;
  st->beta = st->o;
  st->mis = st->o;
  st->light_flags = 0u;
  if (sc->num_lights <= 0) return;
  RfLightSample ls = light_sample(sc, sampler_get(&smp, 0u), sampler_get(&smp, 1u), sampler_get(&smp, 2u));

  /* The emitter point itself, connected to the camera: a path of one segment. */
  /* A point light seen directly would put its whole image in one pixel; camera paths can never
     see it, and Mitsuba shows none: point lights are invisible to the camera, as there. */
  float3 lens0 = camera_lens_point(cam, sampler_get(&smp, RF_LT_LENS_DIM), sampler_get(&smp, RF_LT_LENS_DIM + 1u));
  float u_filter = filter_needs_choice(cam) ? sampler_get(&smp, RF_LT_FILTER_DIM) : 0.5f;
  const int keep = strategy_kept(only, 1, RF_STRATEGY_LIGHT);
  if (light_is_env(ls.flags) && !hide_emitters && keep) {
    /* The environment seen directly: its sampled direction, from the lens, as Mitsuba's
       particle tracer does; the camera ray along it must see nothing within its clip range. */
    float3 w = -ls.n;
    RfCameraConnection ce = camera_connect_direction(cam, w, lens0, u_filter);
    float2 clip = camera_clip(cam, w);
    if (ce.valid && !f3_is_zero(ls.radiance)) {
      float3 c = ls.radiance * (ce.we * ce.cos_cam / ls.pdf_area);
      if (mis) c = c * mis_power(ls.pdf_area, camera_pdf_dir(cam, ce.cos_cam));
      *conn = lt_connection(lens0, w, clip.x, clip.y, record_make(c, ce.px, ce.py));
    }
  }
  RfCameraConnection cc = camera_connect(cam, ls.p, lens0, u_filter);
  float cos_l = light_cos(ls, cc.dir);
  if (cc.valid && cos_l > 0.0f && !light_is_delta(ls.flags) && !light_is_env(ls.flags) && !hide_emitters && keep) {
    float3 org = light_is_delta(ls.flags) ? ls.p : offset_origin(ls.p, ls.n, cc.dir, sc->epsilon);
    float3 seg = lens0 - org;
    float len = f3_length(seg);
    float g = cos_l * cc.cos_cam / (cc.dist * cc.dist);
    float3 c = ls.radiance * (g * cc.we / ls.pdf_area);
    if (mis) {
      /* the only other strategy: the camera ray hits the emitter */
      float p_cam = camera_pdf_dir(cam, cc.cos_cam) * cos_l / (cc.dist * cc.dist);
      float ratio = p_cam / ls.pdf_area;
      c = c * (1.0f / (1.0f + ratio * ratio));
    }
    *conn = lt_connection(org, seg * (1.0f / len), 0.0f, len - (cc.dist - cc.seen), record_make(c, cc.px, cc.py));
  }

  /* Emission: cosine-weighted about a triangle's normal, uniform from a point light. */
  float3 dir;
  float cos_out, pdf_dir;
  if (light_is_env(ls.flags)) {
    /* from a point on the disk of the bounding sphere, uniform by area */
    dir = ls.n;
    ls.p = light_disk_point(ls.spot_axis, dir, sampler_get(&smp, 3u), sampler_get(&smp, 4u));
    cos_out = 1.0f;
  } else if (light_is_infinite(ls.flags)) {
    dir = ls.n;
    cos_out = 1.0f;
  } else if (light_is_delta(ls.flags)) {
    dir = light_sample_cone(ls, sampler_get(&smp, 3u), sampler_get(&smp, 4u));
    cos_out = light_cos(ls, dir);
    if (!(cos_out > 0.0f)) return;
  } else {
    float3 dl = sample_cosine_hemisphere(sampler_get(&smp, 3u), sampler_get(&smp, 4u));
    dir = frame_to_world(frame_from_normal(ls.n), dl);
    cos_out = dl.z;
  }
  pdf_dir = light_emission_pdf(ls, cos_out);
  if (!(pdf_dir > 0.0f) || max_depth < 2) return;
  float3 beta = ls.radiance * (cos_out / (ls.pdf_area * pdf_dir));
  st->o = f3_to_f4(light_is_delta(ls.flags) ? ls.p : offset_origin(ls.p, ls.n, dir, sc->epsilon), pdf_dir);
  st->d = f3_to_f4(dir, cos_out);
  st->beta = f3_to_f4(beta, 1.0f);
  st->mis = make_float4(0.0f, ls.pdf_area, 0.0f, 0.0f);
  st->light_flags = ls.flags;
  st->alive = 1;
}

/* Starts a light path from the samples of `smp`; returns the record of the emitter point seen
   by the camera. */
RF_FN float4 lt_start_with(const RfSceneView* sc, const RfCamera* cam, RfSampler smp, int mis, int max_depth,
                           int hide_emitters, int only, RfLightPath* st) {
  RfLtConnection conn;
  lt_start_vertex(sc, cam, &smp, mis, max_depth, hide_emitters, only, st, &conn);
  return lt_connection_traced(sc, &conn, hide_emitters);
}

/* The stage at vertex y_(n+1), the hit h of the path's ray (a live path): its connection to
   the camera (in *conn) and the direction onward, from the samples of `smp`. The native device
   runs it over a batch of paths, their rays and connections traced as Embree packets. */
RF_FN void lt_vertex(const RfSceneView* sc, const RfCamera* cam, RfSampler* smp_in, int mis, int max_depth,
                     int rr_depth, int hide_emitters, int only, RfLightPath* st, RfHit h, RfLtConnection* conn) {
  *conn = lt_connection_none();
  RfSampler smp = *smp_in;
  float3 o = f4_xyz(st->o), d = f4_xyz(st->d);
  if (h.tri < 0) {
    st->alive = 0;
    return;
  }
  RfSurface surf = surface_at(sc, h, o, d);
  int n = st->depth + 1;
  float dist2 = h.t * h.t;
  float cos_in = fabs(dot(d, surf.ng));
  float cos_prev = st->d.w;
  float3 beta = f4_xyz(st->beta);
  /* A_n: divide by the area pdf with which the light path reached this vertex (from a
     directional light's disk the density is per projected area: no distance term) */
  float conv = (n == 1 && light_is_infinite(st->light_flags)) ? 1.0f : dist2;
  float A = st->beta.w / (st->o.w * cos_in / conv);
  float r1 = st->mis.x, p_l0 = st->mis.y;
  int spec1 = st->mis.z != 0.0f;
  int point_light = light_is_delta(st->light_flags); /* strategy (a) cannot hit it */
  /* area-measure conversion toward y_(n-1); the environment's y_0 is measured by direction */
  float g_prev = (n == 1 && light_is_env(st->light_flags)) ? 1.0f : cos_prev / dist2;

  uint dim = RF_LT_FIRST_BOUNCE_DIM + RF_LT_DIMS_PER_BOUNCE * (uint)(n - 1);
  lt_vertex_expect(st, &smp); /* read from dim + 4 on first */
  float u_lobe;
  RfMaterial m = material_at_vertex(sc, surf, &smp, dim, &u_lobe);
  if (!material_facing(&m, surf)) {
    st->alive = 0; /* the back of a one-sided surface absorbs */
    return;
  }
  int delta = bsdf_is_delta(m);
  float3 wl_w = -d;
  /* a mapped material's frame depends on the camera-side direction: this is the one wl_w
     would give it, a starting point for map_shading_for and map_light_sample */
  RfShading sh = bsdf_shading(sc, &m, surf, wl_w);
  RfFrame fr = sh.f;
  float3 wl = frame_to_local(fr, wl_w);

  /* Connect to the camera: a path of n + 1 segments. */
  /* (a hidden emitter's surface is not seen by the camera) */
  if (!delta && n + 1 <= max_depth && !(hide_emitters && surf.light >= 0) &&
      strategy_kept(only, n + 1, RF_STRATEGY_LIGHT)) {
    float3 lens = camera_lens_point(cam, sampler_get(&smp, dim + 4u), sampler_get(&smp, dim + 5u));
    float u_filter = filter_needs_choice(cam) ? sampler_get(&smp, dim + 6u) : 0.5f;
    RfCameraConnection cc = camera_connect(cam, surf.p, lens, u_filter);
    float cos_c = dot(cc.dir, surf.ng);
    /* a mapped material's frame is the one of the camera-side direction (rf_bump.h, M.6) */
    RfShading sh_c = sh.mapped ? map_shading_for(sh.map, cc.dir) : sh;
    float3 wl_c = sh.mapped ? frame_to_local(sh_c.f, wl_w) : wl;
    float3 wc = frame_to_local(sh_c.f, cc.dir);
    /* the camera behind the surface only through a transmitting lobe (as for NEE in rf_pt.h) */
    int ok = cos_c < 0.0f ? ((m.flags & RF_BSDF_TRANSMISSION) != 0u && wc.z * wl_c.z < 0.0f) : wc.z * wl_c.z > 0.0f;
    if (cc.valid && ok) {
      float3 f =
          bsdf_eval(&m, sc->data, wl_c, wc, RF_IMPORTANCE) *
          (shading_correction(wl_w, cc.dir, surf.ng, sh.mapped ? sh_c.f.n : surf.ns) * shading_factor(sh_c, wl_w));
      if (!f3_is_zero(f)) {
        float3 org = offset_origin(surf.p, surf.ng, cc.dir, sc->epsilon);
        float3 seg = lens - org;
        float len = f3_length(seg);
        float3 c = beta * f * (cc.we * cc.cos_cam / (cc.dist * cc.dist));
        if (mis) {
          float p_cam = camera_pdf_dir(cam, cc.cos_cam) * fabs(cos_c) / (cc.dist * cc.dist);
          float r_conn = bsdf_pdf(&m, sc->data, wc, wl_c) * g_prev;
          float pa, pb;
          if (n == 1) {
            pb = p_cam * A;
            pa = point_light ? 0.0f : pb * r_conn / p_l0;
          } else {
            float x = p_cam * r_conn * A;
            pb = spec1 ? 0.0f : x;
            pa = point_light ? 0.0f : x * r1 / p_l0;
          }
          c = c * (1.0f / (1.0f + pa * pa + pb * pb));
        }
        *conn = lt_connection(org, seg * (1.0f / len), 0.0f, len - (cc.dist - cc.seen), record_make(c, cc.px, cc.py));
      }
    }
  }

  /* Continue only if a vertex further on can still connect within max_depth segments. */
  if (n + 2 > max_depth) {
    st->alive = 0;
    return;
  }
  RfBsdfSample bs;
  float3 wi_w, ns_at = surf.ns;
  if (sh.mapped) {
    /* sampled in the forms the camera-side direction may give the frame (rf_bump.h, M.6) */
    RfMapSample ms = map_light_sample(&m, sc->data, sh.map, wl_w, lobe_number(&smp, dim, u_lobe),
                                      sampler_get(&smp, dim + 1u), sampler_get(&smp, dim + 2u));
    bs = ms.bs;
    wi_w = bs.wi;
    fr = ms.at.f; /* the camera side's frame toward wi, for r(y_n) below */
    wl = frame_to_local(fr, wl_w);
    bs.wi = frame_to_local(fr, wi_w);
    if (!bs.null_lobe) ns_at = fr.n;
  } else {
    bs = bsdf_sample(&m, sc->data, wl, lobe_number(&smp, dim, u_lobe), sampler_get(&smp, dim + 1u),
                     sampler_get(&smp, dim + 2u), RF_IMPORTANCE);
    wi_w = frame_to_world(fr, bs.wi);
  }
  int below = dot(wi_w, surf.ng) < 0.0f;
  if (bs.pdf <= 0.0f || f3_is_zero(bs.weight) || below != bs.transmitted) {
    st->alive = 0;
    return;
  }
  beta = beta * bs.weight * shading_correction(wl_w, wi_w, surf.ng, ns_at);
  float pdf_w = bs.pdf; /* for a delta lobe, its probability */
  if (mis) {
    /* r(y_n): the camera side's pdf of sampling toward y_(n-1), arriving from y_(n+1) */
    float r_here = (bs.is_delta ? bsdf_delta_lobe_prob(&m, sc->data, bs.wi, wl, bs.null_lobe)
                                : bsdf_pdf(&m, sc->data, bs.wi, wl)) *
                   g_prev;
    if (n == 1) {
      r1 = r_here;
      spec1 = bs.is_delta;
    } else {
      A *= r_here;
    }
  }
  if (n >= rr_depth) {
    float q = fmax(0.0f, 1.0f - f3_max_component(beta));
    if (sampler_get(&smp, dim + 3u) < q) {
      st->alive = 0;
      return;
    }
    beta = beta * (1.0f / (1.0f - q));
  }
  st->o = f3_to_f4(offset_origin(surf.p, surf.ng, wi_w, sc->epsilon), pdf_w);
  st->d = f3_to_f4(wi_w, fabs(dot(wi_w, surf.ng)));
  st->beta = f3_to_f4(beta, A);
  st->mis = make_float4(r1, p_l0, spec1 ? 1.0f : 0.0f, 0.0f);
  st->depth = n;
}

/* Traces the path's next segment to vertex y_(n+1), connects it to the camera, and samples
   the direction onward, from the samples of `smp`: the stage above with its queries at once.
   Returns that vertex's record (or the empty one). */
RF_FN float4 lt_bounce_with(const RfSceneView* sc, const RfCamera* cam, RfSampler smp, int mis, int max_depth,
                            int rr_depth, int hide_emitters, int only, RfLightPath* st) {
  if (!st->alive) return record_empty();
  RfHit h = scene_intersect(sc, f4_xyz(st->o), f4_xyz(st->d));
  RfLtConnection conn;
  lt_vertex(sc, cam, &smp, mis, max_depth, rr_depth, hide_emitters, only, st, h, &conn);
  return lt_connection_traced(sc, &conn, hide_emitters);
}

/* Light path `index` of the Sobol sequence (light tracing, IBPT's light pass). */
RF_FN float4 lt_start(const RfSceneView* sc, const RfCamera* cam, rf_u64 index, uint seed, int mis, int max_depth,
                      int hide_emitters, RfLightPath* st) {
  return lt_start_with(sc, cam, lt_sampler(sc, index, seed), mis, max_depth, hide_emitters, 0, st);
}
RF_FN float4 lt_bounce(const RfSceneView* sc, const RfCamera* cam, uint seed, int mis, int max_depth, int rr_depth,
                       int hide_emitters, RfLightPath* st) {
  return lt_bounce_with(sc, cam, lt_sampler(sc, st->index, seed), mis, max_depth, rr_depth, hide_emitters, 0, st);
}

#endif
