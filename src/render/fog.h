#pragma once
// Fog on a ray segment (RenderSettings::Fog): the fraction f of the radiance
// at the far end that reaches the near one; the segment gains (1 - f) x the
// fog's colour. The three OpenGL modes depend on the segment's length only;
// the height mode (POV-Ray's ground fog) integrates its density along the
// segment in closed form.

#include "scene/scene.h"

#include <algorithm>
#include <cmath>

namespace whitted {

/// Optical depth of the height fog along y(s) = y0 + s dy, s in [0, z]: density
/// d where y <= base, d e^(-(y - base) / falloff) above; z may be infinite.
inline double height_fog_depth(double density, double base, double falloff, double y0, double dy,
                               double z) {
  if (!(density > 0.0) || !(z > 0.0)) return 0.0;
  const double h = std::max(falloff, 1e-30);
  double depth = 0.0;
  // Where the segment crosses the base, if it does: below it the density is constant.
  double a = 0.0, c = z;  // the part above the base is [a, c]
  if (y0 <= base) {
    if (dy <= 0.0) return density * z;  // below the base all the way
    const double cross = (base - y0) / dy;
    if (cross >= z) return density * z;
    depth += density * cross;
    a = cross;
  } else if (dy < 0.0) {
    const double cross = (base - y0) / dy;  // > 0
    if (cross < z) {
      if (!std::isfinite(z)) return INFINITY;
      depth += density * (z - cross);
      c = cross;
    }
  }
  const double k = dy / h;  // the density decays by e^(-k) per unit of s
  const double length = c - a;
  // Integrated from the end where the density is highest (the lower one), so
  // the exponentials only shrink: no 0 x inf however many falloffs it spans.
  const double low = k >= 0.0 ? a : c;
  const double at_low = density * std::exp(-(std::max(y0 + low * dy, base) - base) / h);
  if (std::isfinite(length) && std::abs(k * length) < 1e-6) {
    depth += at_low * length;
  } else if (k != 0.0) {
    const double rest = std::isfinite(length) ? -std::expm1(-std::abs(k) * length) : 1.0;
    depth += at_low / std::abs(k) * rest;
  } else {
    return INFINITY;  // level and infinite, above the base
  }
  return depth;
}

/// The fraction of a segment's radiance that survives the fog over length z
/// (world units) from `org` along unit `dir`; `base` is the height fog's base in
/// the scene's float coordinates.
inline float fog_keep(const RenderSettings::Fog& fog, float base, Vec3 org, Vec3 dir, float z) {
  using Mode = RenderSettings::Fog::Mode;
  switch (fog.mode) {
    case Mode::kNone:
      return 1.f;
    case Mode::kLinear: {
      if (!(z < kInfinity)) return 0.f;
      const float span = fog.end - fog.start;
      if (!(span > 0.f)) return z < fog.start ? 1.f : 0.f;
      return std::clamp((fog.end - z) / span, 0.f, 1.f);
    }
    case Mode::kExp:
      return fog.density > 0.f ? std::exp(-fog.density * z) : 1.f;  // 0 x inf is no fog
    case Mode::kExp2: {
      if (!(fog.density > 0.f)) return 1.f;
      const float dz = fog.density * z;
      return std::exp(-dz * dz);
    }
    case Mode::kHeight:
      return static_cast<float>(
          std::exp(-height_fog_depth(fog.density, base, fog.falloff, org.y, dir.y, z)));
  }
  return 1.f;
}

}  // namespace whitted
