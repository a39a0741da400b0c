#pragma once
// Which part of a primitive lies in a cell: the exact overlap that the kd-tree's
// perfect splits and the octree's and grid's cell lists need. A triangle's
// box overlaps many cells its surface never enters; clipping the triangle
// itself keeps only the cells it does.

#include "core/aabb.h"
#include "scene/geometry.h"

#include <cstdint>

namespace whitted {

/// The part of primitive `prim` (whose box is `prim_box`) inside `cell`: a
/// triangle is clipped exactly (Sutherland-Hodgman against the six planes, in
/// double), other kinds use their box. Widened by a hair and clamped to the
/// cell, so rounding never drops a primitive from a cell it touches; empty
/// when it misses the cell.
Aabb clip_to_cell(const Geometry& g, uint32_t prim, const Aabb& prim_box, const Aabb& cell);

/// Whether the primitive touches `cell` widened by a relative 1e-6, so that a
/// primitive within rounding of a cell's face is listed on both sides of it.
bool touches_cell(const Geometry& g, uint32_t prim, const Aabb& prim_box, const Aabb& cell);

}  // namespace whitted
