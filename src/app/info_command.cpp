#include "app/info_command.h"

#include "app/app.h"
#include "app/stats_json.h"
#include "core/error.h"
#include "scene/io/load.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace whitted {

CLI::App* add_info_command(CLI::App& app, InfoArgs& a) {
  CLI::App* cmd = app.add_subcommand("info", "Print what a scene file loads to, without rendering");
  cmd->add_option("scene", a.scene, "Scene file (.json, .gltf, .glb, .nff, .obj, .ply)")
      ->required();
  cmd->add_option("--camera", a.camera, "glTF: which camera, by index (from 0) or name");
  cmd->add_option("--json", a.json, "Also write the summary as JSON");
  return cmd;
}

namespace {

const char* light_type(LightType t) {
  switch (t) {
    case LightType::kPoint:
      return "point";
    case LightType::kDirectional:
      return "directional";
    case LightType::kSpot:
      return "spot";
  }
  return "?";
}

/// What the Whitted model does with a material, in a few words.
std::string material_role(const Material& m) {
  std::string r = m.is_transmissive() ? (m.thin_walled ? "thin transmissive" : "refractive")
                  : m.is_reflective() ? "reflective"
                                      : "diffuse";
  if (m.pbr) r += m.pbr->metallic >= 1.f ? " (glTF metal)" : " (glTF)";
  if (m.is_medium() && m.priority != 0) r += ", priority " + std::to_string(m.priority);
  if (max_component(m.absorption) > 0.f) r += ", absorbing";
  return r;
}

/// Every per-hit input a material reads: textures, emission, coverage, sidedness.
std::vector<std::string> material_uses(const Material& m) {
  std::vector<std::string> u;
  if (m.diffuse_texture >= 0) u.push_back(m.pbr ? "base colour texture" : "diffuse texture");
  if (m.pbr && m.pbr->metallic_roughness_texture >= 0) u.push_back("metallic-roughness texture");
  if (m.pbr && m.pbr->transmission_texture >= 0) u.push_back("transmission texture");
  if (m.is_emissive()) u.push_back(m.emission_texture >= 0 ? "emission texture" : "emission");
  if (m.normal_texture >= 0) u.push_back("normal map");
  if (m.alpha_mode == AlphaMode::kMask) {
    char cut[48];
    std::snprintf(cut, sizeof cut, "cut-out (alpha < %g)", double(m.alpha_cutoff));
    u.push_back(cut);
  }
  if (m.alpha_mode == AlphaMode::kBlend) u.push_back("blended coverage");
  if (!m.double_sided) u.push_back("one-sided");
  return u;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

int run_info(const InfoArgs& a) {
  LoadOptions options;
  options.camera = a.camera;
  const Scene s = load_scene(a.scene, options);
  const Geometry& g = s.geometry;
  nlohmann::json j;
  j["scene"] = a.scene;
  j["primitives"] = {{"triangles", g.triangle_count()},
                     {"spheres", g.sphere_radius.size()},
                     {"quadrics", g.quadrics.size()},
                     {"planes", g.plane_point.size()},
                     {"unbounded_quadrics", g.open_quadrics.size()}};
  j["vertices"] = g.positions.size();
  j["vertex_normals"] = !g.vertex_normals.empty();
  j["vertex_uvs"] = !g.vertex_uvs.empty();
  j["objects"] = s.object_count;
  std::printf("%s\n", a.scene.c_str());
  std::printf(
      "  primitives: %u triangles (%zu vertices%s%s), %zu spheres, %zu quadrics, %zu planes, "
      "%zu unbounded quadrics; %u objects\n",
      g.triangle_count(), g.positions.size(), g.vertex_normals.empty() ? "" : ", normals",
      g.vertex_uvs.empty() ? "" : ", uvs", g.sphere_radius.size(), g.quadrics.size(),
      g.plane_point.size(), g.open_quadrics.size(), s.object_count);

  // World bounds of the bounded primitives (their boxes are relative to the floating origin).
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  g.bounds(boxes, centres);
  Aabb box;
  for (const Aabb& b : boxes) box.extend(b);
  if (!box.empty()) {
    const DVec3 lo = DVec3(box.lo) + s.origin, hi = DVec3(box.hi) + s.origin;
    std::printf("  bounds: (%.6g, %.6g, %.6g) .. (%.6g, %.6g, %.6g)\n", lo.x, lo.y, lo.z, hi.x,
                hi.y, hi.z);
    j["bounds"] = {{"lo", {lo.x, lo.y, lo.z}}, {"hi", {hi.x, hi.y, hi.z}}};
  }

  std::printf("  materials: %zu (index 0 is the default grey)\n", s.materials.size());
  j["materials"] = nlohmann::json::array();
  for (size_t i = 0; i < s.materials.size(); ++i) {
    const Material& m = s.materials[i];
    const std::vector<std::string> uses = material_uses(m);
    if (i < 64)
      std::printf("    %zu %s: %s%s%s\n", i, m.name.c_str(), material_role(m).c_str(),
                  uses.empty() ? "" : "; uses ", joined(uses).c_str());
    j["materials"].push_back({{"name", m.name}, {"role", material_role(m)}, {"uses", uses}});
  }
  if (s.materials.size() > 64) std::printf("    ... %zu more\n", s.materials.size() - 64);
  if (!g.vertex_colors.empty()) std::printf("  vertex colours: yes (tint the base colour)\n");
  j["vertex_colors"] = !g.vertex_colors.empty();
  const SceneCatalogue& cat = s.catalogue;
  if (!cat.scenes.empty()) {
    std::printf("  scenes: %zu\n", cat.scenes.size());
    for (size_t i = 0; i < cat.scenes.size(); ++i)
      std::printf("    %zu %s%s\n", i, cat.scenes[i].empty() ? "(unnamed)" : cat.scenes[i].c_str(),
                  int(i) == cat.scene ? " (loaded)" : "");
  }
  if (!cat.cameras.empty()) {
    std::printf("  cameras: %zu (choose with --camera INDEX or NAME)\n", cat.cameras.size());
    for (size_t i = 0; i < cat.cameras.size(); ++i)
      std::printf("    %zu %s%s\n", i, cat.cameras[i].c_str(),
                  int(i) == cat.camera ? " (used)" : "");
  }
  j["file_scenes"] = cat.scenes;
  j["file_cameras"] = cat.cameras;
  j["textures"] = nlohmann::json::array();
  if (!s.textures.empty()) std::printf("  textures: %zu\n", s.textures.size());
  for (const Texture& t : s.textures) {
    const std::string what = t.kind == TextureKind::kChecker ? "checker" : t.file;
    std::printf("    %s\n", what.c_str());
    j["textures"].push_back(what);
  }

  std::printf("  lights: %zu\n", s.lights.size());
  j["lights"] = nlohmann::json::array();
  for (const Light& l : s.lights) {
    const DVec3 p = DVec3(l.position) + s.origin;
    if (l.type == LightType::kDirectional)
      std::printf("    directional towards (%.4g, %.4g, %.4g), radiance (%.4g, %.4g, %.4g)\n",
                  l.direction.x, l.direction.y, l.direction.z, l.radiance.r, l.radiance.g,
                  l.radiance.b);
    else
      std::printf("    %s at (%.6g, %.6g, %.6g), radiance (%.4g, %.4g, %.4g)\n", light_type(l.type),
                  p.x, p.y, p.z, l.radiance.r, l.radiance.g, l.radiance.b);
    j["lights"].push_back({{"type", light_type(l.type)},
                           {"position", {p.x, p.y, p.z}},
                           {"direction", {l.direction.x, l.direction.y, l.direction.z}},
                           {"radiance", {l.radiance.r, l.radiance.g, l.radiance.b}}});
  }

  const Camera& c = s.camera;
  const DVec3 eye = DVec3(c.eye) + s.origin;
  const bool persp = c.type == CameraType::kPerspective;
  std::printf("  camera: %s at (%.6g, %.6g, %.6g) looking (%.4g, %.4g, %.4g), %s %.4g\n",
              persp ? "perspective" : "orthographic", eye.x, eye.y, eye.z, c.forward.x, c.forward.y,
              c.forward.z, persp ? "fov_y_deg" : "height", persp ? c.fov_y_deg : c.ortho_height);
  j["camera"] = {{"type", persp ? "perspective" : "orthographic"},
                 {"eye", {eye.x, eye.y, eye.z}},
                 {"forward", {c.forward.x, c.forward.y, c.forward.z}},
                 {"fov_y_deg", c.fov_y_deg},
                 {"height", c.ortho_height}};
  std::printf("  image: %d x %d, spp %d, max depth %d, min contribution %g\n", s.image.width,
              s.image.height, s.settings.spp, s.settings.max_depth, s.settings.min_contribution);
  j["image"] = {s.image.width, s.image.height};
  j["render"] = {{"spp", s.settings.spp},
                 {"max_depth", s.settings.max_depth},
                 {"min_contribution", s.settings.min_contribution}};
  std::printf("  warnings: %zu\n", s.warnings.messages.size());
  for (const std::string& w : s.warnings.messages) std::printf("    %s\n", w.c_str());
  j["warnings"] = s.warnings.messages;
  if (!a.json.empty()) write_text_file(a.json, j.dump(2) + "\n");
  return kExitOk;
}

}  // namespace whitted
