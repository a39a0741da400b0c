#pragma once
// RenderPlan: what the scene actually uses, decided once before rendering, so a
// scene never pays for machinery it does not need (DESIGN.md 1).

#include "scene/scene.h"

#include <string>

namespace whitted {

struct RenderPlan {
  bool shadow_rays = true;   ///< lights and geometry that could occlude them
  bool reflection = true;    ///< some material reflects (or refracts: Fresnel and TIR reflect)
  bool refraction = true;    ///< some material transmits: media stack and Snell
  bool fresnel = true;       ///< some transmissive material uses Fresnel
  std::string accel;         ///< the structure actually used
  std::string accel_reason;  ///< why it differs from the one asked for, if it does
};

/// Below this many bounded primitives a structure costs more than it saves.
inline constexpr uint32_t kMinPrimitivesForStructure = 4;

RenderPlan make_plan(const Scene& scene, const std::string& requested_accel);

}  // namespace whitted
