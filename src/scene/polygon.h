#pragma once
// Triangulation of one planar (or nearly planar) polygon by ear clipping, for
// mesh files whose faces have more than three corners: a fan, which
// tinyobjloader makes, covers the outside of a concave polygon.

#include "core/math.h"

#include <span>
#include <vector>

namespace whitted {

/// Polygons with more corners than this are fanned: ear clipping is quadratic,
/// and a hostile file could ask for millions of corners in one face.
inline constexpr size_t kMaxEarClipCorners = 1024;

/// Appends triangles (indices into `corners`, in the polygon's winding) that
/// tile the polygon: ears clipped in the plane of its Newell normal. A
/// polygon with no ear left (self-intersecting, or all corners on one line)
/// has its remaining corners fanned.
void triangulate_polygon(std::span<const DVec3> corners, std::vector<glm::uvec3>& out);

}  // namespace whitted
