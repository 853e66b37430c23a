/* rf_camera.h: the pinhole and thin-lens camera: primary rays, and the importance that
 * light paths need (docs/estimators.md, "Camera importance"), with the clip planes and the
 * film's reconstruction filter (rf_filter.h).
 *
 * The image plane sits at distance 1 along w and spans A = 4 tan_x tan_y, centred at
 * (shift_x, shift_y): off the axis for a crop window or a principal point offset (docs/
 * estimators.md, "Camera window"). Importance is normalized over the whole image:
 * We(w) = 1 / (A cos^4 theta) inside the frustum, so that
 * the integral of We cos over the image's directions is 1 and a record weighted by We lands in
 * the film with the same W H / N factor as a camera path's radiance.
 *
 * Every function of the shared code takes the camera by pointer (private memory on an OpenCL
 * device, where kernels pass their argument's address), as the BSDFs take the material: by
 * value, the host compiler copied its 128 bytes into each call it did not inline (lt_vertex,
 * camera_connect_direction). cachegrind, cornell.xml lt on the native device: 3.3 % fewer
 * estimated cycles per light path (2026-12-24).
 */
#ifndef RF_CAMERA_H
#define RF_CAMERA_H
#include "rf_filter.h"
#include "rf_math.h"
#include "rf_sampling.h"
#include "rf_types.h"

/* Primary ray direction (unit) through film position (px, py) in pixels, y down. */
RF_FN float3 camera_direction(const RfCamera* c, float px, float py) {
  float sx = (2.0f * px / (float)c->width - 1.0f) * c->tan_x + c->shift_x;
  float sy = (1.0f - 2.0f * py / (float)c->height) * c->tan_y + c->shift_y;
  return f3_normalize(f4_xyz(c->w) + f4_xyz(c->u) * sx + f4_xyz(c->v) * sy);
}

RF_FN float camera_plane_area(const RfCamera* c) { return 4.0f * c->tan_x * c->tan_y; }

/* A point on the lens (uniform on the aperture disk, concentric mapping as Mitsuba's
   thinlens); the camera position for a pinhole. */
RF_FN float3 camera_lens_point(const RfCamera* c, float u1, float u2) {
  if (c->lens_radius <= 0.0f) return f4_xyz(c->pos);
  float2 d = sample_concentric_disk(u1, u2);
  return f4_xyz(c->pos) + f4_xyz(c->u) * (d.x * c->lens_radius) + f4_xyz(c->v) * (d.y * c->lens_radius);
}

/* The primary ray through film position (px, py) from lens point `lens`: toward the point that
   the pinhole direction reaches on the plane in focus. */
RF_FN float3 camera_ray_direction(const RfCamera* c, float px, float py, float3 lens) {
  float3 d = camera_direction(c, px, py);
  if (c->lens_radius <= 0.0f) return d;
  float3 focus = f4_xyz(c->pos) + d * (c->focus_distance / dot(d, f4_xyz(c->w)));
  return f3_normalize(focus - lens);
}

/* Solid-angle pdf of the primary direction with cosine cos_cam to the view axis (positions
   uniform over the image plane): 1 / (A cos^3). */
RF_FN float camera_pdf_dir(const RfCamera* c, float cos_cam) {
  return 1.0f / (camera_plane_area(c) * cos_cam * cos_cam * cos_cam);
}

/* The part of a primary ray from lens point `lens` along d (unit) that the camera sees: t in
   (near, far) / cos, the clip planes being depths along the view axis (Mitsuba's). */
RF_FN float2 camera_clip(const RfCamera* c, float3 d) {
  float dz = dot(d, f4_xyz(c->w));
  return make_float2(c->near_clip / dz, c->far_clip / dz);
}

/* A connection from a scene point to the camera. */
typedef struct {
  int valid;     /* 0: behind the camera, outside its clip planes, or outside the film */
  uint px, py;   /* pixel (chosen by the filter: rf_filter.h) */
  float3 dir;    /* unit, from the point toward the camera */
  float dist;    /* to the lens point */
  float seen;    /* the length of the segment from the point that the camera sees (to the near plane) */
  float cos_cam; /* cosine at the camera */
  float we;      /* importance We = 1 / (A cos^4), times the filter's record weight */
} RfCameraConnection;

/* The camera's view along unit direction d (lens point toward the scene) from lens point
   `lens`: the film position it images, the pixel u_filter chooses among those whose filter
   reaches it, and the importance. For a thin lens the film position is where the ray from the
   lens point crosses the plane in focus, seen from the lens centre; importance per lens point
   is the pinhole's (the 1 / lens area of We cancels the lens point's pdf). dist and seen are
   left to the caller. */
RF_FN RfCameraConnection camera_connect_direction(const RfCamera* c, float3 d, float3 lens, float u_filter) {
  RfCameraConnection k;
  k.valid = 0;
  k.px = 0u;
  k.py = 0u;
  k.dir = -d;
  k.dist = RF_INF;
  k.seen = RF_INF;
  k.cos_cam = dot(d, f4_xyz(c->w));
  k.we = 0.0f;
  if (!(k.cos_cam > 1e-6f)) return k;
  float3 q = d; /* the direction from the lens centre that images the point */
  if (c->lens_radius > 0.0f) q = lens + d * (c->focus_distance / k.cos_cam) - f4_xyz(c->pos);
  float qz = dot(q, f4_xyz(c->w));
  if (!(qz > 0.0f)) return k;
  float sx = (dot(q, f4_xyz(c->u)) / qz - c->shift_x) / c->tan_x; /* in [-1, 1] inside the image */
  float sy = (dot(q, f4_xyz(c->v)) / qz - c->shift_y) / c->tan_y;
  float fx = (sx + 1.0f) * 0.5f * (float)c->width;
  float fy = (1.0f - sy) * 0.5f * (float)c->height;
  /* with sample_border, film positions up to the filter's reach past the edge count too */
  float margin = c->sample_border ? maxf(0.0f, c->filter_radius - 0.5f) : 0.0f;
  if (!(fx >= -margin && fx < (float)c->width + margin && fy >= -margin && fy < (float)c->height + margin)) return k;
  float weight = 1.0f;
  int x, y;
  if (filter_needs_choice(c)) {
    x = filter_choose_pixel(c, fx, c->width, &u_filter, &weight);
    y = filter_choose_pixel(c, fy, c->height, &u_filter, &weight);
    if (x < 0 || y < 0) return k;
  } else { /* the box filter's pixel is the one the position falls in */
    x = (int)fx < c->width ? (int)fx : c->width - 1;
    y = (int)fy < c->height ? (int)fy : c->height - 1;
  }
  k.px = (uint)x;
  k.py = (uint)y;
  float c2 = k.cos_cam * k.cos_cam;
  k.we = weight / (camera_plane_area(c) * c2 * c2);
  k.valid = 1;
  return k;
}

/* Connects scene point p to lens point `lens` (camera_lens_point): invalid outside the clip
   planes; `seen` is the length of the segment from p that camera rays would test (up to the
   near plane). */
RF_FN RfCameraConnection camera_connect(const RfCamera* c, float3 p, float3 lens, float u_filter) {
  float3 v = p - lens;
  float dist = f3_length(v);
  RfCameraConnection k = camera_connect_direction(c, v * (1.0f / dist), lens, u_filter);
  k.dist = dist;
  float depth = dot(p - f4_xyz(c->pos), f4_xyz(c->w));
  if (!(depth >= c->near_clip && depth <= c->far_clip)) k.valid = 0;
  k.seen = dist * (1.0f - c->near_clip / depth);
  return k;
}

#endif
