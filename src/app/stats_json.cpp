#include "app/stats_json.h"

#include "core/error.h"
#include "core/output_file.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace whitted {

double mrays_per_second(const RenderResult& r) {
  return r.render_s > 0 ? static_cast<double>(r.counters.total()) / r.render_s * 1e-6 : 0.0;
}

std::string render_stats_json(const std::string& scene_path, const Scene& scene,
                              const RenderResult& r, const RenderTimes& t) {
  using nlohmann::json;
  const RayCounters& c = r.counters;
  json j;
  j["scene"] = scene_path;
  j["accel"] = r.plan.accel;
  j["image"] = {scene.image.width, scene.image.height};
  const double pixels = double(scene.image.width) * double(scene.image.height);
  if (r.aa == RenderOptions::Aa::kAdaptive) {
    j["sampling"] = {{"aa", "adaptive"},
                     {"threshold", r.adaptive.threshold},
                     {"depth", r.adaptive.depth},
                     {"samples_per_pixel", double(c.of(RayKind::kCamera)) / pixels}};
  } else {
    j["sampling"] = {{"aa", scene.settings.spp == 1 ? "none" : "uniform"},
                     {"spp", scene.settings.spp},
                     {"samples_per_pixel", double(c.of(RayKind::kCamera)) / pixels}};
  }
  j["spp"] = scene.settings.spp;
  j["max_depth"] = scene.settings.max_depth;
  j["time_s"] = {
      {"load", t.load_s}, {"build", t.build_s}, {"render", t.render_s}, {"total", t.total_s}};
  j["rays"] = {{"camera", c.of(RayKind::kCamera)},
               {"shadow", c.of(RayKind::kShadow)},
               {"reflection", c.of(RayKind::kReflection)},
               {"refraction", c.of(RayKind::kRefraction)},
               {"total", c.total()}};
  j["hits"] = {{"camera", c.camera_hits}, {"shadow_cache", c.shadow_cache_hits}};
  // Medium surfaces (render/interfaces.h): coincident-surface queries, and
  // surfaces passed as no interface.
  j["interfaces"] = {{"queries", c.interface_queries}, {"false_hits", c.false_hits}};
  j["deepest_depth"] = c.deepest;
  j["mrays_per_s"] = mrays_per_second(r);
  json off = json::array();
  for (size_t i = 0; i < kSkipNames.size(); ++i)
    if (!r.plan.switches.enabled[i]) off.push_back(kSkipNames[i]);
  // The first four keys keep their first meaning (keys are only ever added).
  j["plan"] = {{"shadow_rays", r.plan.shadow_rays},
               {"reflection", r.plan.reflection},
               {"refraction", r.plan.refraction},
               {"fresnel", r.plan.has_fresnel},
               {"uses",
                {{"lights_and_geometry", r.plan.has_lights_and_geometry},
                 {"reflective", r.plan.has_reflective},
                 {"transmissive", r.plan.has_transmissive},
                 {"fresnel", r.plan.has_fresnel}}},
               {"runs",
                {{"shadow_rays", r.plan.shadow_rays},
                 {"back_light_shadow_rays", r.plan.back_light_shadow_rays},
                 {"reflection", r.plan.reflection},
                 {"zero_weight_reflection", r.plan.zero_weight_reflection},
                 {"refraction", r.plan.refraction},
                 {"zero_weight_refraction", r.plan.zero_weight_refraction}}},
               {"skips_off", off},
               {"accel", r.plan.accel},
               {"accel_reason", r.plan.accel_reason}};
  j["accel_stats"] = {{"name", r.accel.name},
                      {"build_ms", r.accel.build_ms},
                      {"primitives", r.accel.primitives},
                      {"bytes", r.accel.bytes},
                      {"bytes_per_prim", r.accel.bytes_per_primitive()},
                      {"nodes", r.accel.nodes},
                      {"leaves", r.accel.leaves},
                      {"max_depth", r.accel.max_depth},
                      {"avg_leaf_size", r.accel.avg_leaf_size},
                      {"sah_cost", r.accel.sah_cost}};
  j["primitives"] = {{"triangles", scene.geometry.triangle_count()},
                     {"spheres", scene.geometry.sphere_radius.size()},
                     {"quadrics", scene.geometry.quadrics.size()},
                     {"planes", scene.geometry.plane_point.size()},
                     {"unbounded_quadrics", scene.geometry.open_quadrics.size()}};
  j["lights"] = scene.lights.size();
  j["nonfinite"] = {
      {"pixels", r.nonfinite_pixels},
      {"first", r.nonfinite_pixels ? json::array({r.first_nonfinite_x, r.first_nonfinite_y})
                                   : json(nullptr)},
      {"written_as",
       {scene.settings.error_color.r, scene.settings.error_color.g, scene.settings.error_color.b}}};
  return j.dump(2) + "\n";
}

void write_text_file(const std::string& path, const std::string& text) {
  write_output_file(path, text, true);  // --stats /dev/stdout is written in place
}

}  // namespace whitted
