#pragma once
// The convenience shapes of the scene format as quadrics in a local frame whose
// y axis runs from `base` along `axis` (DESIGN.md 4.1). Each shape, caps
// included, is one object, so media tracking sees one closed solid.

#include "scene/builder.h"

namespace whitted {

/// Local frame: origin at `base`, y along `axis` (unit length: local y in [0, |axis|]).
DMat4 axis_frame(DVec3 base, DVec3 axis);

/// Truncated cone with radius r0 at the base and r1 at the top (r0 == r1: cylinder).
void add_cone(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double r0, double r1,
              bool capped, uint32_t material);
/// Paraboloid x^2 + z^2 = (r^2/h) y with its vertex at `base`, radius r at the top.
void add_paraboloid(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double radius,
                    bool capped, uint32_t material);
/// Hyperboloid of one sheet: waist radius at mid-height, end_radius at both ends.
void add_hyperboloid(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double waist_radius,
                     double end_radius, bool capped, uint32_t material);
/// Axis-aligned (in local space) ellipsoid.
void add_ellipsoid(SceneBuilder& b, const DMat4& xf, DVec3 centre, DVec3 radii, uint32_t material);

/// True when the linear part of `m` is a rotation times a uniform scale (a
/// sphere stays a sphere); `scale` receives that factor.
bool is_similarity(const DMat4& m, double& scale);

}  // namespace whitted
