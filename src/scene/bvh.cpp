#include "scene/bvh.h"

#include <algorithm>
#include <cfloat>

#include "shared/rf_bvh.h"

namespace rf {
namespace {

struct Box {
  float lo[3] = {FLT_MAX, FLT_MAX, FLT_MAX};
  float hi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
  void grow(const float* p) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  void grow(const Box& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
  float area() const {
    float d[3];
    for (int a = 0; a < 3; ++a) d[a] = std::max(0.0f, hi[a] - lo[a]);
    return 2.0f * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
  }
};

struct Builder {
  std::vector<Box> boxes;
  std::vector<float> centroids;  // 3 per triangle
  std::vector<int> idx;
  std::vector<RfBvhNode> nodes;
  int max_leaf = 4;
  int depth = 0;

  int make_leaf(int node, int begin, int end, const Box& b) {
    RfBvhNode& n = nodes[node];
    for (int a = 0; a < 3; ++a) {
      n.bmin[a] = b.lo[a];
      n.bmax[a] = b.hi[a];
    }
    n.offset = begin;
    n.count = end - begin;
    return node;
  }

  // Builds the subtree of triangles idx[begin, end); returns its node index.
  int build(int begin, int end, int level) {
    depth = std::max(depth, level + 1);
    int node = static_cast<int>(nodes.size());
    nodes.push_back(RfBvhNode{});
    Box b, cb;
    for (int i = begin; i < end; ++i) {
      b.grow(boxes[idx[i]]);
      cb.grow(&centroids[3 * idx[i]]);
    }
    int n = end - begin;
    if (n <= max_leaf) return make_leaf(node, begin, end, b);

    // Binned SAH (Wald, "On fast construction of SAH-based BVHs", 2007) over 16 bins per axis.
    constexpr int kBins = 16;
    float best_cost = FLT_MAX;
    int best_axis = -1, best_split = 0;
    for (int a = 0; a < 3; ++a) {
      float extent = cb.hi[a] - cb.lo[a];
      if (extent <= 0.0f) continue;
      Box bin_box[kBins];
      int bin_count[kBins] = {};
      float scale = kBins / extent;
      for (int i = begin; i < end; ++i) {
        int k = std::min(kBins - 1, static_cast<int>((centroids[3 * idx[i] + a] - cb.lo[a]) * scale));
        bin_box[k].grow(boxes[idx[i]]);
        bin_count[k]++;
      }
      float right_area[kBins];
      int right_count[kBins];
      Box acc;
      int cnt = 0;
      for (int k = kBins - 1; k > 0; --k) {
        acc.grow(bin_box[k]);
        cnt += bin_count[k];
        right_area[k] = acc.area();
        right_count[k] = cnt;
      }
      Box left;
      int lc = 0;
      for (int k = 1; k < kBins; ++k) {
        left.grow(bin_box[k - 1]);
        lc += bin_count[k - 1];
        if (lc == 0 || right_count[k] == 0) continue;
        float cost = left.area() * lc + right_area[k] * right_count[k];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = a;
          best_split = k;
        }
      }
    }
    int mid;
    int axis = best_axis;
    float leaf_cost = b.area() * n;
    bool too_deep = level >= RF_BVH_STACK - 8;
    if (axis >= 0 && !too_deep) {
      if (best_cost >= leaf_cost && n <= 16) return make_leaf(node, begin, end, b);
      float scale = kBins / (cb.hi[axis] - cb.lo[axis]);
      auto it = std::partition(idx.begin() + begin, idx.begin() + end, [&](int t) {
        int k = std::min(kBins - 1, static_cast<int>((centroids[3 * t + axis] - cb.lo[axis]) * scale));
        return k < best_split;
      });
      mid = static_cast<int>(it - idx.begin());
    } else {
      // Coincident centroids (or a pathologically deep tree): split by count along the
      // widest axis, which keeps the depth logarithmic.
      axis = 0;
      for (int a = 1; a < 3; ++a)
        if (cb.hi[a] - cb.lo[a] > cb.hi[axis] - cb.lo[axis]) axis = a;
      mid = begin + n / 2;
      std::nth_element(idx.begin() + begin, idx.begin() + mid, idx.begin() + end,
                       [&](int x, int y) { return centroids[3 * x + axis] < centroids[3 * y + axis]; });
    }
    if (mid == begin || mid == end) mid = begin + n / 2;
    build(begin, mid, level + 1);
    int right = build(mid, end, level + 1);
    RfBvhNode& nd = nodes[node];
    for (int a = 0; a < 3; ++a) {
      nd.bmin[a] = b.lo[a];
      nd.bmax[a] = b.hi[a];
    }
    nd.offset = right;
    nd.count = -(axis + 1);
    return node;
  }
};

}  // namespace

BvhBuildResult build_bvh(const std::vector<float>& tri_verts, int max_leaf) {
  Builder bld;
  bld.max_leaf = max_leaf;
  int n = static_cast<int>(tri_verts.size() / 9);
  bld.boxes.resize(n);
  bld.centroids.resize(3 * n);
  bld.idx.resize(n);
  for (int t = 0; t < n; ++t) {
    const float* v = &tri_verts[9 * t];
    for (int k = 0; k < 3; ++k) bld.boxes[t].grow(v + 3 * k);
    for (int a = 0; a < 3; ++a) bld.centroids[3 * t + a] = (v[a] + v[3 + a] + v[6 + a]) / 3.0f;
    bld.idx[t] = t;
  }
  bld.nodes.reserve(2 * n);
  bld.build(0, n, 0);
  BvhBuildResult r;
  r.nodes = std::move(bld.nodes);
  r.order = std::move(bld.idx);
  r.depth = bld.depth;
  return r;
}

}  // namespace rf
