/* rf_camera.h: the pinhole camera: primary rays, and the importance that light paths need
 * (docs/estimators.md, "Camera importance").
 *
 * The image plane sits at distance 1 along w and spans A = 4 tan_x tan_y. Importance is
 * normalized over the whole image: We(w) = 1 / (A cos^4 theta) inside the frustum, so that
 * the integral of We cos over the image's directions is 1 and a record weighted by We lands in
 * the film with the same W H / N factor as a camera path's radiance.
 */
#ifndef RF_CAMERA_H
#define RF_CAMERA_H
#include "rf_math.h"
#include "rf_sampling.h"
#include "rf_types.h"

/* Primary ray direction (unit) through film position (px, py) in pixels, y down. */
RF_FN float3 camera_direction(RfCamera c, float px, float py) {
  float sx = (2.0f * px / (float)c.width - 1.0f) * c.tan_x;
  float sy = (1.0f - 2.0f * py / (float)c.height) * c.tan_y;
  return f3_normalize(f4_xyz(c.w) + f4_xyz(c.u) * sx + f4_xyz(c.v) * sy);
}

RF_FN float camera_plane_area(RfCamera c) { return 4.0f * c.tan_x * c.tan_y; }

/* A point on the lens (uniform on the aperture disk, concentric mapping as Mitsuba's
   thinlens); the camera position for a pinhole. */
RF_FN float3 camera_lens_point(RfCamera c, float u1, float u2) {
  if (c.lens_radius <= 0.0f) return f4_xyz(c.pos);
  float2 d = sample_concentric_disk(u1, u2);
  return f4_xyz(c.pos) + f4_xyz(c.u) * (d.x * c.lens_radius) + f4_xyz(c.v) * (d.y * c.lens_radius);
}

/* The primary ray through film position (px, py) from lens point `lens`: toward the point that
   the pinhole direction reaches on the plane in focus. */
RF_FN float3 camera_ray_direction(RfCamera c, float px, float py, float3 lens) {
  float3 d = camera_direction(c, px, py);
  if (c.lens_radius <= 0.0f) return d;
  float3 focus = f4_xyz(c.pos) + d * (c.focus_distance / dot(d, f4_xyz(c.w)));
  return f3_normalize(focus - lens);
}

/* Solid-angle pdf of the primary direction with cosine cos_cam to the view axis (positions
   uniform over the image plane): 1 / (A cos^3). */
RF_FN float camera_pdf_dir(RfCamera c, float cos_cam) {
  return 1.0f / (camera_plane_area(c) * cos_cam * cos_cam * cos_cam);
}

/* A connection from a scene point to the pinhole. */
typedef struct {
  int valid;   /* 0: behind the camera or outside the image */
  uint px, py; /* pixel */
  float3 dir;  /* unit, from the point toward the camera */
  float dist;
  float cos_cam; /* cosine at the camera */
  float we;      /* importance We = 1 / (A cos^4) */
} RfCameraConnection;

/* Connects scene point p to lens point `lens` (camera_lens_point). For a thin lens the pixel is
   where the ray from the lens point through p crosses the plane in focus, seen from the lens
   centre; importance per lens point is the pinhole's (the 1 / lens area of We cancels the lens
   point's pdf). */
RF_FN RfCameraConnection camera_connect(RfCamera c, float3 p, float3 lens) {
  RfCameraConnection k;
  k.valid = 0;
  k.px = 0u;
  k.py = 0u;
  float3 v = p - lens;
  k.dist = f3_length(v);
  float3 d = v * (1.0f / k.dist);
  k.dir = -d;
  k.cos_cam = dot(d, f4_xyz(c.w));
  k.we = 0.0f;
  if (!(k.cos_cam > 1e-6f)) return k;
  float3 q = d; /* the direction from the lens centre that images p */
  if (c.lens_radius > 0.0f) q = lens + d * (c.focus_distance / k.cos_cam) - f4_xyz(c.pos);
  float qz = dot(q, f4_xyz(c.w));
  if (!(qz > 0.0f)) return k;
  float sx = dot(q, f4_xyz(c.u)) / qz / c.tan_x; /* in [-1, 1] inside the image */
  float sy = dot(q, f4_xyz(c.v)) / qz / c.tan_y;
  float fx = (sx + 1.0f) * 0.5f * (float)c.width;
  float fy = (1.0f - sy) * 0.5f * (float)c.height;
  if (!(fx >= 0.0f && fx < (float)c.width && fy >= 0.0f && fy < (float)c.height)) return k;
  k.px = (uint)fx;
  k.py = (uint)fy;
  if (k.px >= (uint)c.width) k.px = (uint)c.width - 1u;
  if (k.py >= (uint)c.height) k.py = (uint)c.height - 1u;
  float c2 = k.cos_cam * k.cos_cam;
  k.we = 1.0f / (camera_plane_area(c) * c2 * c2);
  k.valid = 1;
  return k;
}

#endif
