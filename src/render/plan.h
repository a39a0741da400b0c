#pragma once
// RenderPlan (DESIGN.md 1): the scene is analysed once before rendering and
// only the paths it needs run. Each skip can be switched off for measurement
// (`whitted render --plan-off`); a skip never changes a pixel, only the work.

#include "scene/scene.h"

#include <array>
#include <string>

namespace whitted {

/// The skips, each with what switching it off makes the integrator do instead.
enum class Skip : uint8_t {
  kShadowRays,   ///< no light loop without lights or without geometry to occlude them
  kBackLights,   ///< no shadow ray to a light behind the surface (n.l <= 0); off: traced, unused
  kReflection,   ///< no reflection ray of zero weight; off: one at every hit below max depth
  kRefraction,   ///< no refraction, medium tracking or Fresnel without transmission; off:
                 ///< the whole refraction path and a refraction ray at every hit
  kBruteForce,   ///< no structure below kMinPrimitivesForStructure; off: the one asked for
  kShadowCache,  ///< a shadow ray first tests the light's last occluder; off: always traversed
  kFog,          ///< no fog code without fog; off: the segment walk for every ray
  kCount,
};

inline constexpr std::array<const char*, size_t(Skip::kCount)> kSkipNames = {
    "shadow-rays", "back-lights", "reflection", "refraction", "brute-force", "shadow-cache", "fog"};

/// Which skips may be applied (all, unless switched off).
struct PlanSwitches {
  std::array<bool, size_t(Skip::kCount)> enabled{true, true, true, true, true, true, true};
  bool on(Skip s) const { return enabled[size_t(s)]; }
  /// "reflection,back-lights" or "all"; throws InputError naming the option.
  static PlanSwitches parse_off(const std::string& list);
};

struct RenderPlan {
  // What the scene uses.
  bool has_lights_and_geometry = true;
  bool has_reflective = true;    ///< some material reflects (kr > 0)
  bool has_transmissive = true;  ///< some material transmits (kt > 0)
  bool has_fresnel = true;       ///< some transmissive material uses Fresnel
  // What runs.
  bool shadow_rays = true;              ///< the light loop
  bool back_light_shadow_rays = false;  ///< shadow rays to lights behind the surface
  bool reflection = true;               ///< the reflection path (per material: kr > 0)
  bool zero_weight_reflection = false;  ///< reflection rays whatever kr
  bool refraction = true;               ///< the refraction path (per material: kt > 0)
  bool zero_weight_refraction = false;  ///< the refraction path at every hit
  bool shadow_cache = true;             ///< per-light last occluder tested first
  uint32_t medium_objects = 0;          ///< objects of refracting solids (Material::is_medium)
  bool has_priorities = false;          ///< some medium has a priority other than 0
  bool has_fog = false;
  /// Media can meet (two medium objects or more): each medium hit asks for a
  /// coincident second surface and false hits are passed (render/interfaces.h).
  /// Not a skip: with one medium the query could still find an opaque surface
  /// touching it and change the image, so it is the scene's property, not a switch.
  bool interfaces = false;
  /// Rays walk their segments (false hits, absorption and fog per segment).
  bool segment_walk = false;
  std::string accel;         ///< the structure actually used
  std::string accel_reason;  ///< why it differs from the one asked for, if it does
  PlanSwitches switches;
  /// One line per decision, for --stats and the summary.
  std::string describe() const;
};

/// Below this many bounded primitives no structure is built. Measured
/// (bench/plan-skips.sh, docs/performance.md): with 1-3 spheres brute force is
/// 14-41 % slower than the BVH when they cover part of the view (the root box
/// turns background rays away with one slab test) and 3-5 % faster only when
/// they fill it, so only a scene with nothing bounded goes without one.
inline constexpr uint32_t kMinPrimitivesForStructure = 1;

RenderPlan make_plan(const Scene& scene, const std::string& requested_accel,
                     const PlanSwitches& switches = {});

}  // namespace whitted
