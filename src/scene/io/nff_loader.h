#pragma once
// NFF, the format of Eric Haines' Standard Procedural Databases
// (../shared/scenes/spd/README.md), parsed by tokens, with the SPD rendering
// rules as defaults: depth 5, no contribution cutoff, positional lights of
// intensity sqrt(n) / (2 n) and the same ambient.

#include "scene/builder.h"

#include <string>

namespace whitted {

/// Loads an NFF file. At top level (`top_level`) its viewpoint, background and
/// resolution set the camera, background and image size; in an include only
/// lights and objects are taken. Throws InputError as "file:line: what was expected".
void load_nff(SceneBuilder& builder, const std::string& path, const DMat4& xf, bool top_level);

/// Triangulates a simple polygon (convex or concave) by ear clipping in the
/// plane of its first three vertices; returns index triples into `poly`.
std::vector<glm::uvec3> triangulate_polygon(const std::vector<DVec3>& poly);

}  // namespace whitted
