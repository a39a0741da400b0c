#include "render/plan.h"

#include "accel/list.h"

#include <vector>

namespace whitted {

RenderPlan make_plan(const Scene& scene, const std::string& requested_accel) {
  const Geometry& g = scene.geometry;
  std::vector<bool> used(scene.materials.size(), false);
  for (uint32_t p = 0; p < g.primitive_count(); ++p) used[g.material_of(p)] = true;
  RenderPlan plan;
  plan.reflection = plan.refraction = plan.fresnel = false;
  for (size_t m = 0; m < used.size(); ++m) {
    if (!used[m]) continue;
    const Material& mat = scene.materials[m];
    plan.reflection = plan.reflection || mat.is_reflective() || mat.is_transmissive();
    plan.refraction = plan.refraction || mat.is_transmissive();
    plan.fresnel = plan.fresnel || (mat.is_transmissive() && mat.fresnel);
  }
  if (scene.settings.max_depth <= 1) plan.reflection = plan.refraction = false;
  plan.shadow_rays = !scene.lights.empty() && g.primitive_count() > 0;
  plan.accel = requested_accel;
  if (g.bounded_count() < kMinPrimitivesForStructure && requested_accel != ListAccel::kName) {
    plan.accel = ListAccel::kName;
    plan.accel_reason = "fewer than " + std::to_string(kMinPrimitivesForStructure) +
                        " bounded primitives: brute force is cheapest";
  }
  return plan;
}

}  // namespace whitted
