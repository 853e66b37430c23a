/* rf_texture.h: textures (bitmaps and checkerboards, as Mitsuba 3's `bitmap` and
 * `checkerboard`) and the environment emitter (`constant` and `envmap`).
 *
 * Bitmaps: texel (x, y) is centred at uv ((x + 0.5) / W, (y + 0.5) / H), row 0 being the
 * image's first (top) row; bilinear or nearest lookup with repeat, mirror or clamp wrapping.
 *
 * Environment maps (latitude-longitude, Mitsuba's convention): a local direction d has
 * u = atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi; columns are centred at (x + 0.5) / W and
 * rows span the poles, row y at v = y / (H - 1); bilinear between the four texels, periodic
 * in u. Sampling picks one of the W x (H - 1) bilinear cells from a piecewise-constant
 * distribution whose weight is the brightest corner of the cell times its solid angle (so
 * that no cell with radiance has zero density), then a point uniform in (u, v) inside it.
 * The distribution lives in the scene's float data at env_dist: the marginal CDF over rows
 * (H - 1 floats), then one conditional CDF per row (W floats each).
 */
#ifndef RF_TEXTURE_H
#define RF_TEXTURE_H
#include "rf_sampling.h"
#include "rf_types.h"

RF_FN int texel_wrap(int i, int n, int mode) {
  if (mode == RF_WRAP_CLAMP) return i < 0 ? 0 : (i >= n ? n - 1 : i);
  if (mode == RF_WRAP_MIRROR) {
    int p = 2 * n;
    int k = i % p;
    if (k < 0) k += p;
    return k < n ? k : p - 1 - k;
  }
  int k = i % n;
  return k < 0 ? k + n : k;
}

RF_FN float3 texel_fetch(RF_GLOBAL const float* data, int offset, int width, int x, int y) {
  RF_GLOBAL const float* p = data + offset + 3 * (y * width + x);
  return make_float3(p[0], p[1], p[2]);
}

/* Bilinear blend of texels (x0, y0), (x1, y0), (x0, y1), (x1, y1) with weights (wx, wy). */
RF_FN float3 texel_bilinear(RF_GLOBAL const float* data, int offset, int width, int x0, int x1, int y0, int y1,
                            float wx, float wy) {
  float3 a = texel_fetch(data, offset, width, x0, y0) * (1.0f - wx) + texel_fetch(data, offset, width, x1, y0) * wx;
  float3 b = texel_fetch(data, offset, width, x0, y1) * (1.0f - wx) + texel_fetch(data, offset, width, x1, y1) * wx;
  return a * (1.0f - wy) + b * wy;
}

RF_FN float3 texture_eval(RF_GLOBAL const RfTexture* texs, RF_GLOBAL const float* data, int ti, float2 uv_in) {
  RfTexture t = texs[ti];
  float u = t.uv_row0.x * uv_in.x + t.uv_row0.y * uv_in.y + t.uv_row0.z;
  float v = t.uv_row1.x * uv_in.x + t.uv_row1.y * uv_in.y + t.uv_row1.z;
  if (t.type == RF_TEX_CHECKER) {
    /* color0 where both coordinates are in the same half of their unit cell */
    int mu = u - floor(u) > 0.5f, mv = v - floor(v) > 0.5f;
    return mu == mv ? f4_xyz(t.color0) : f4_xyz(t.color1);
  }
  float x = u * (float)t.width, y = v * (float)t.height;
  if (!t.bilinear) {
    int ix = texel_wrap((int)floor(x), t.width, t.wrap), iy = texel_wrap((int)floor(y), t.height, t.wrap);
    return texel_fetch(data, t.offset, t.width, ix, iy);
  }
  x -= 0.5f;
  y -= 0.5f;
  float fx = floor(x), fy = floor(y);
  float wx = x - fx, wy = y - fy;
  int x0 = texel_wrap((int)fx, t.width, t.wrap), x1 = texel_wrap((int)fx + 1, t.width, t.wrap);
  int y0 = texel_wrap((int)fy, t.height, t.wrap), y1 = texel_wrap((int)fy + 1, t.height, t.wrap);
  return texel_bilinear(data, t.offset, t.width, x0, x1, y0, y1, wx, wy);
}

/* The gradient (d/du, d/dv) of a texture's luminance at uv, for bump maps (rf_bump.h), as
   Mitsuba 3.9.1's bitmap eval_1_grad computes it: the derivative of the bilinear blend of the
   four texels' luminances in texel units, taken through the transpose of the uv transform's
   linear part, then scaled by the resolution (W, H) (Mitsuba applies the resolution last, so
   for a rotated or sheared transform of a non-square image this is not the exact derivative).
   Nearest lookup: zero, as in Mitsuba (a step's derivative). Mitsuba has no gradient of a
   checkerboard (its render stops); the loader refuses one under a bump map. */
RF_FN float2 texture_grad1(RF_GLOBAL const RfTexture* texs, RF_GLOBAL const float* data, int ti, float2 uv_in) {
  RfTexture t = texs[ti];
  if (t.type != RF_TEX_BITMAP || !t.bilinear) return make_float2(0.0f, 0.0f);
  float u = t.uv_row0.x * uv_in.x + t.uv_row0.y * uv_in.y + t.uv_row0.z;
  float v = t.uv_row1.x * uv_in.x + t.uv_row1.y * uv_in.y + t.uv_row1.z;
  float x = u * (float)t.width - 0.5f, y = v * (float)t.height - 0.5f;
  float fx = floor(x), fy = floor(y);
  float wx = x - fx, wy = y - fy;
  int x0 = texel_wrap((int)fx, t.width, t.wrap), x1 = texel_wrap((int)fx + 1, t.width, t.wrap);
  int y0 = texel_wrap((int)fy, t.height, t.wrap), y1 = texel_wrap((int)fy + 1, t.height, t.wrap);
  float f00 = luminance(texel_fetch(data, t.offset, t.width, x0, y0));
  float f10 = luminance(texel_fetch(data, t.offset, t.width, x1, y0));
  float f01 = luminance(texel_fetch(data, t.offset, t.width, x0, y1));
  float f11 = luminance(texel_fetch(data, t.offset, t.width, x1, y1));
  float dx = (1.0f - wy) * (f10 - f00) + wy * (f11 - f01);
  float dy = (1.0f - wx) * (f01 - f00) + wx * (f11 - f10);
  return make_float2((t.uv_row0.x * dx + t.uv_row1.x * dy) * (float)t.width,
                     (t.uv_row0.y * dx + t.uv_row1.y * dy) * (float)t.height);
}

/* ---- environment ---- */

RF_FN float3 env_to_local(RfLight l, float3 d) {
  return make_float3(dot(f4_xyz(l.env_row0), d), dot(f4_xyz(l.env_row1), d), dot(f4_xyz(l.env_row2), d));
}
RF_FN float3 env_to_world(RfLight l, float3 d) {
  return make_float3(l.env_row0.x * d.x + l.env_row1.x * d.y + l.env_row2.x * d.z,
                     l.env_row0.y * d.x + l.env_row1.y * d.y + l.env_row2.y * d.z,
                     l.env_row0.z * d.x + l.env_row1.z * d.y + l.env_row2.z * d.z);
}

/* (u', v) of the map's cell grid for a local direction: u' is u shifted by half a texel. */
RF_FN float2 env_cell_uv(RfLight l, float3 d) {
  float u = atan2(d.x, -d.z) * (0.5f * RF_INV_PI) - 0.5f / (float)l.env_width;
  float v = acos(clamp(d.y, -1.0f, 1.0f)) * RF_INV_PI;
  return make_float2(u - floor(u), v);
}

/* Radiance arriving from world direction d (pointing away from the scene). */
RF_FN float3 env_radiance(RF_GLOBAL const RfTexture* texs, RF_GLOBAL const float* data, RfLight l, float3 d) {
  if (l.texture < 0) return f4_xyz(l.radiance);
  RfTexture t = texs[l.texture];
  float2 c = env_cell_uv(l, env_to_local(l, d));
  int W = t.width, H = t.height;
  float x = c.x * (float)W, y = c.y * (float)(H - 1);
  int ix = (int)x, iy = (int)y;
  if (ix > W - 1) ix = W - 1;
  if (iy > H - 2) iy = H - 2;
  float wx = x - (float)ix, wy = y - (float)iy;
  int ix1 = ix + 1 == W ? 0 : ix + 1;
  /* radiance holds the scale */
  return texel_bilinear(data, t.offset, W, ix, ix1, iy, iy + 1, wx, wy) * f4_xyz(l.radiance);
}

RF_FN float env_cdf_at(RF_GLOBAL const float* cdf, int i) { return i < 0 ? 0.0f : cdf[i]; }

/* Solid-angle density of env_sample_dir() choosing world direction d (not counting the
   emitter's selection probability). */
RF_FN float env_pdf(RF_GLOBAL const float* data, RfLight l, float3 d) {
  if (l.texture < 0) return 0.25f * RF_INV_PI;
  float3 dl = env_to_local(l, d);
  float2 c = env_cell_uv(l, dl);
  int W = l.env_width, R = l.env_height; /* R = H - 1 rows of cells */
  int ix = (int)(c.x * (float)W), iy = (int)(c.y * (float)R);
  if (ix > W - 1) ix = W - 1;
  if (iy > R - 1) iy = R - 1;
  RF_GLOBAL const float* marg = data + l.env_dist;
  RF_GLOBAL const float* cond = marg + R + iy * W;
  float p = (env_cdf_at(marg, iy) - env_cdf_at(marg, iy - 1)) * (env_cdf_at(cond, ix) - env_cdf_at(cond, ix - 1));
  float sin_t = sqrt(maxf(0.0f, 1.0f - dl.y * dl.y));
  return sin_t > 0.0f ? p * (float)(W * R) / (2.0f * RF_PI * RF_PI * sin_t) : 0.0f;
}

/* A world direction toward the environment (pointing away from the scene) and its density. */
RF_FN float3 env_sample_dir(RF_GLOBAL const float* data, RfLight l, float u1, float u2, float* pdf) {
  if (l.texture < 0) {
    *pdf = 0.25f * RF_INV_PI;
    return sample_uniform_sphere(u1, u2);
  }
  int W = l.env_width, R = l.env_height;
  RF_GLOBAL const float* marg = data + l.env_dist;
  int iy = sample_cdf(marg, 1, R, u2);
  float c0 = env_cdf_at(marg, iy - 1), c1 = marg[iy];
  float fy = c1 > c0 ? clamp((u2 - c0) / (c1 - c0), 0.0f, 1.0f) : 0.5f;
  RF_GLOBAL const float* cond = marg + R + iy * W;
  int ix = sample_cdf(cond, 1, W, u1);
  float d0 = env_cdf_at(cond, ix - 1), d1 = cond[ix];
  float fx = d1 > d0 ? clamp((u1 - d0) / (d1 - d0), 0.0f, 1.0f) : 0.5f;
  float u = ((float)ix + fx) / (float)W + 0.5f / (float)W;
  float v = ((float)iy + fy) / (float)R;
  float st, ct;
  st = sincos_f(v * RF_PI, &ct);
  float cp;
  float sp = sincos_f(u * 2.0f * RF_PI, &cp);
  float3 dl = make_float3(sp * st, ct, -cp * st);
  float p = (c1 - c0) * (d1 - d0);
  *pdf = st > 0.0f ? p * (float)(W * R) / (2.0f * RF_PI * RF_PI * st) : 0.0f;
  return env_to_world(l, dl);
}

#endif
