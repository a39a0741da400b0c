#pragma once
// The binary tree the BVH builders produce before it is flattened into
// BvhNodes: shared by the binned SAH build (bvh_build.cpp) and the
// spatial-split build (sbvh_build.cpp).

#include "accel/bvh.h"

#include <memory>

namespace whitted {

struct BuildNode {
  Aabb box;
  uint32_t begin = 0, end = 0;  ///< a leaf's primitives: ids[begin, end)
  int axis = 0;
  std::unique_ptr<BuildNode> left, right;
};

/// Stich et al. 2009 ("Spatial splits in bounding volume hierarchies"), the
/// split search of Embree's high-quality build: at every node the binned
/// object split competes with a binned spatial split that clips straddling
/// triangles at the plane and lists them on both sides. `ids` holds the
/// bounded primitives on entry and the leaves' references on return (a
/// primitive may appear in several leaves, never twice in one).
std::unique_ptr<BuildNode> build_spatial_split_tree(const Bvh::Config& config,
                                                    const Geometry& geometry,
                                                    std::span<const Aabb> boxes,
                                                    std::vector<uint32_t>& ids);

}  // namespace whitted
