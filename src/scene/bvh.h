// bvh.h: bounding volume hierarchy construction on the host (binned SAH).
#pragma once
#include <vector>

#include "shared/rf_types.h"

namespace rf {

struct BvhBuildResult {
  std::vector<RfBvhNode> nodes;
  std::vector<int> order;  // order[i] = input triangle stored at position i
  int depth = 0;
};

// `tri_verts` holds three vertices (x,y,z each) per triangle. Leaves hold at most
// `max_leaf` triangles; the tree never exceeds the traversal stack (RF_BVH_STACK).
BvhBuildResult build_bvh(const std::vector<float>& tri_verts, int max_leaf = 4);

}  // namespace rf
