#include "render/plan.h"

#include "accel/list.h"
#include "core/error.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

namespace whitted {

PlanSwitches PlanSwitches::parse_off(const std::string& list) {
  PlanSwitches s;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "all") {
      s.enabled.fill(false);
      continue;
    }
    bool known = false;
    for (size_t i = 0; i < kSkipNames.size(); ++i)
      if (item == kSkipNames[i]) {
        s.enabled[i] = false;
        known = true;
      }
    if (!known) {
      std::string names = "all";
      for (const char* n : kSkipNames) names += std::string(", ") + n;
      throw InputError("--plan-off: unknown skip '" + item + "' (expected: " + names + ")");
    }
  }
  return s;
}

RenderPlan make_plan(const Scene& scene, const std::string& requested_accel,
                     const PlanSwitches& switches) {
  const Geometry& g = scene.geometry;
  std::vector<bool> used(scene.materials.size(), false);
  for (uint32_t p = 0; p < g.primitive_count(); ++p) used[g.material_of(p)] = true;
  RenderPlan plan;
  plan.switches = switches;
  plan.has_reflective = plan.has_transmissive = plan.has_fresnel = false;
  for (size_t m = 0; m < used.size(); ++m) {
    if (!used[m]) continue;
    const Material& mat = scene.materials[m];
    plan.has_reflective = plan.has_reflective || mat.is_reflective();
    plan.has_transmissive = plan.has_transmissive || mat.is_transmissive();
    plan.has_fresnel = plan.has_fresnel || (mat.is_transmissive() && mat.fresnel);
  }
  {
    std::vector<uint32_t> media;  // object ids, deduplicated below
    for (uint32_t p = 0; p < g.primitive_count(); ++p) {
      const Material& mat = scene.materials[g.material_of(p)];
      if (!mat.is_medium()) continue;
      plan.has_priorities = plan.has_priorities || mat.priority != 0;
      const uint32_t object = g.object_of(p);
      if (media.empty() || media.back() != object) media.push_back(object);
    }
    std::sort(media.begin(), media.end());
    plan.medium_objects =
        static_cast<uint32_t>(std::unique(media.begin(), media.end()) - media.begin());
  }
  plan.has_fog = scene.settings.fog.mode != RenderSettings::Fog::Mode::kNone;
  plan.has_lights_and_geometry = !scene.lights.empty() && g.primitive_count() > 0;
  const bool secondary = scene.settings.max_depth > 1;

  plan.shadow_rays = plan.has_lights_and_geometry || !switches.on(Skip::kShadowRays);
  plan.back_light_shadow_rays = !switches.on(Skip::kBackLights);
  plan.shadow_cache = switches.on(Skip::kShadowCache);
  // Transmissive materials reflect too (Fresnel, total internal reflection),
  // and the SPD's ray tree spawns a reflection ray from them whatever kr.
  plan.reflection = secondary && (plan.has_reflective || plan.has_transmissive ||
                                  !switches.on(Skip::kReflection));
  plan.zero_weight_reflection = secondary && !switches.on(Skip::kReflection);
  plan.refraction = secondary && (plan.has_transmissive || !switches.on(Skip::kRefraction));
  plan.zero_weight_refraction = secondary && !switches.on(Skip::kRefraction);
  // Shadow rays track media too when they pass transmissive objects.
  plan.interfaces =
      (plan.refraction || scene.settings.transmissive_shadows) && plan.medium_objects >= 2;
  plan.segment_walk = plan.interfaces || plan.has_fog || !switches.on(Skip::kFog);
  plan.accel = requested_accel;
  if (switches.on(Skip::kBruteForce) && g.bounded_count() < kMinPrimitivesForStructure &&
      requested_accel != ListAccel::kName) {
    plan.accel = ListAccel::kName;
    plan.accel_reason = "no bounded primitive: nothing for a structure to hold";
  }
  return plan;
}

std::string RenderPlan::describe() const {
  std::ostringstream o;
  auto line = [&](Skip s, bool applies, const std::string& what) {
    char head[48];
    std::snprintf(head, sizeof head, "  %-12s %-16s ", kSkipNames[size_t(s)],
                  !switches.on(s) ? "off (measuring)"
                  : applies       ? "applies"
                                  : "not applicable");
    o << head << what << "\n";
  };
  line(Skip::kShadowRays, !shadow_rays,
       has_lights_and_geometry ? "lights and geometry to occlude them: shadow rays traced"
                               : "no lights or no geometry: no shadow rays");
  line(Skip::kBackLights, !back_light_shadow_rays,
       "no shadow ray to a light behind the surface (n.l <= 0)");
  line(Skip::kReflection, !zero_weight_reflection && !has_reflective && !has_transmissive,
       has_reflective || has_transmissive
           ? "reflective or transmissive materials: reflection rays where kr > 0"
           : "no reflective material: no reflection path");
  line(Skip::kRefraction, !refraction,
       has_transmissive ? std::string("transmissive materials: refraction and medium tracking") +
                              (has_fresnel ? ", Fresnel" : ", no Fresnel")
                        : "no transmissive material: no refraction, media or Fresnel");
  line(Skip::kBruteForce, !accel_reason.empty(),
       accel_reason.empty() ? "structure: " + accel : "list: " + accel_reason);
  line(Skip::kShadowCache, shadow_cache && shadow_rays,
       "a shadow ray first tests the primitive that last occluded its light in this tile");
  line(Skip::kFog, !segment_walk,
       std::string(has_fog ? "fog on every segment outside the media" : "no fog: no fog code") +
           (interfaces ? "; " + std::to_string(medium_objects) +
                             " media: coincident surfaces and priorities resolved at each "
                             "medium hit"
                       : ""));
  return o.str();
}

}  // namespace whitted
