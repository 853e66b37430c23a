/* rf_bvh.h: ray-triangle intersection and BVH traversal (closest hit and occlusion). */
#ifndef RF_BVH_H
#define RF_BVH_H
#include "rf_scene_view.h"

#define RF_BVH_STACK 64

typedef struct {
  float t;
  float b1, b2; /* barycentrics of v1 and v2 */
  int tri;      /* -1: no hit */
} RfHit;

/* Moller-Trumbore; returns t in (tmin, tmax) or -1. */
RF_FN float intersect_triangle(RfTriangle tri, float3 o, float3 d, float tmin, float tmax, float* b1, float* b2) {
  float3 e1 = f4_xyz(tri.e1);
  float3 e2 = f4_xyz(tri.e2);
  float3 p = cross(d, e2);
  float det = dot(e1, p);
  if (fabs(det) < 1e-12f) return -1.0f;
  float inv = 1.0f / det;
  float3 s = o - f4_xyz(tri.v0);
  float u = dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  float3 q = cross(s, e1);
  float v = dot(d, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  float t = dot(e2, q) * inv;
  if (t <= tmin || t >= tmax) return -1.0f;
  *b1 = u;
  *b2 = v;
  return t;
}

/* Slab test; returns the entry distance or RF_INF when the box is missed. */
RF_FN float intersect_box(RF_GLOBAL const RfBvhNode* n, float3 o, float3 inv_d, float tmax) {
  float tx0 = (n->bmin[0] - o.x) * inv_d.x, tx1 = (n->bmax[0] - o.x) * inv_d.x;
  float ty0 = (n->bmin[1] - o.y) * inv_d.y, ty1 = (n->bmax[1] - o.y) * inv_d.y;
  float tz0 = (n->bmin[2] - o.z) * inv_d.z, tz1 = (n->bmax[2] - o.z) * inv_d.z;
  float t0 = maxf(maxf(minf(tx0, tx1), minf(ty0, ty1)), maxf(minf(tz0, tz1), 0.0f));
  float t1 = minf(minf(maxf(tx0, tx1), maxf(ty0, ty1)), minf(maxf(tz0, tz1), tmax));
  return t0 <= t1 ? t0 : RF_INF;
}

RF_FN float3 safe_inverse(float3 d) {
  return make_float3(1.0f / (fabs(d.x) > 1e-20f ? d.x : 1e-20f), 1.0f / (fabs(d.y) > 1e-20f ? d.y : 1e-20f),
                     1.0f / (fabs(d.z) > 1e-20f ? d.z : 1e-20f));
}

#if !RF_DEVICE
/* On the host, a scene view may carry another ray engine (the native device's Embree scene,
   device/embree_scene.cpp), injected as this table: its query then answers every query below
   with the same contract as bvh_traverse. The shared code calls it and knows nothing else. */
struct RfRayEngine {
  RfHit (*query)(const struct RfRayEngine* engine, float3 o, float3 d, float tmin, float tmax, int any_hit,
                 int skip_emitters);
};
#endif

/* Traversal shared by closest-hit (any_hit = 0) and occlusion (any_hit = 1) queries. Both
   children's boxes are tested at their parent; the nearer hit child is visited first and the
   farther one pushed only if it was hit, so missed subtrees cost one box test and no load. */
RF_FN RfHit bvh_traverse(const RfSceneView* sc, float3 o, float3 d, float tmin, float tmax, int any_hit,
                         int skip_emitters) {
#if !RF_DEVICE
  if (sc->engine) return sc->engine->query(sc->engine, o, d, tmin, tmax, any_hit, skip_emitters);
#endif
  RfHit hit;
  hit.t = tmax;
  hit.tri = -1;
  hit.b1 = 0.0f;
  hit.b2 = 0.0f;
  float3 inv_d = safe_inverse(d);
  int stack[RF_BVH_STACK];
  int sp = 0;
  int node = 0;
  if (intersect_box(sc->nodes, o, inv_d, hit.t) >= RF_INF) return hit;
  for (;;) {
    RF_GLOBAL const RfBvhNode* n = sc->nodes + node;
    if (n->count > 0) {
      int first = n->offset, last = n->offset + n->count;
      for (int i = first; i < last; ++i) {
        float b1, b2;
        RfTriangle tri = sc->tris[i];
        float t = intersect_triangle(tri, o, d, tmin, hit.t, &b1, &b2);
        if (t > 0.0f && !(skip_emitters && tri_light(tri) >= 0)) {
          hit.t = t;
          hit.tri = i;
          hit.b1 = b1;
          hit.b2 = b2;
          if (any_hit) return hit;
        }
      }
    } else {
      int a = node + 1, b = n->offset;
      float ta = intersect_box(sc->nodes + a, o, inv_d, hit.t);
      float tb = intersect_box(sc->nodes + b, o, inv_d, hit.t);
      if (ta < RF_INF && tb < RF_INF) {
        if (tb < ta) {
          int tmp = a;
          a = b;
          b = tmp;
        }
        stack[sp++] = b;
        node = a;
        continue;
      }
      if (ta < RF_INF) {
        node = a;
        continue;
      }
      if (tb < RF_INF) {
        node = b;
        continue;
      }
    }
    /* pop the next subtree that can still hold a closer hit */
    if (sp == 0) break;
    node = stack[--sp];
  }
  return hit;
}

RF_FN RfHit scene_intersect(const RfSceneView* sc, float3 o, float3 d) {
  return bvh_traverse(sc, o, d, 0.0f, RF_INF, 0, 0);
}
/* 1 when the open segment from o along d up to tmax is blocked. */
RF_FN int scene_occluded(const RfSceneView* sc, float3 o, float3 d, float tmax) {
  return bvh_traverse(sc, o, d, 0.0f, tmax, 1, 0).tri >= 0;
}
/* What the camera sees: hits in (tmin, tmax) (its clip planes), area emitters passed through
   when they are hidden (Mitsuba's hide_emitters). */
RF_FN RfHit camera_intersect(const RfSceneView* sc, float3 o, float3 d, float tmin, float tmax, int hide_emitters) {
  return bvh_traverse(sc, o, d, tmin, tmax, 0, hide_emitters);
}
RF_FN int camera_occluded(const RfSceneView* sc, float3 o, float3 d, float tmin, float tmax, int hide_emitters) {
  return bvh_traverse(sc, o, d, tmin, tmax, 1, hide_emitters).tri >= 0;
}

#endif
