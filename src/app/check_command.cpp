#include "app/app.h"
#include "app/lab_commands.h"
#include "app/stats_json.h"
#include "lab/cross_check.h"
#include "scene/io/load.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace whitted {

namespace {

nlohmann::json answer_json(const RayAnswer& a) {
  if (!a.hit) return "miss";
  if (a.prim == kNoPrimitive) return "occluded";
  return {{"prim", a.prim}, {"t", a.t}};
}

std::string answer_text(const RayAnswer& a) {
  if (!a.hit) return "miss";
  if (a.prim == kNoPrimitive) return "occluded";
  char buf[64];
  std::snprintf(buf, sizeof buf, "prim %u t %.9g", a.prim, a.t);
  return buf;
}

}  // namespace

CLI::App* add_check_command(CLI::App& app, CheckArgs& a) {
  CLI::App* cmd =
      app.add_subcommand("check", "Cross-check every structure ray by ray against list and Embree");
  cmd->add_option("scene", a.scene, "Scene file")->required();
  cmd->add_option("--accel", a.accel, "Structures: all or a comma-separated list")
      ->default_val(a.accel);
  cmd->add_option("--rays", a.rays, "Approximate number of rays over all kinds")
      ->check(CLI::Range(10, 100000000));
  cmd->add_option("--seed", a.seed, "Seed of the random rays");
  cmd->add_option("--json", a.json, "Write the results as JSON");
  cmd->add_option("--accel-opt", a.accel_opts, "Structure setting NAME.KEY=VALUE (repeatable)");
  return cmd;
}

int run_check(const CheckArgs& a) {
  const std::vector<std::string> accels = parse_accelerator_list(a.accel);
  CheckOptions options;
  options.rays = a.rays;
  options.seed = a.seed;
  for (const std::string& o : a.accel_opts) options.accel_options.set(o);
  Scene scene = load_scene(a.scene);
  for (const std::string& w : scene.warnings.messages)
    std::fprintf(stderr, "warning: %s\n", w.c_str());

  const SceneIntersector reference(scene.geometry,
                                   build_accelerator("bvh", scene.geometry, options.accel_options));
  const std::vector<RaySet> sets = check_ray_sets(scene, reference, options);
  size_t total = 0;
  std::printf("check %s: %u primitives;", a.scene.c_str(), scene.geometry.primitive_count());
  for (const RaySet& s : sets) {
    std::printf(" %s %zu", s.name.c_str(), s.rays.size());
    total += s.rays.size();
  }
  std::printf(" (%zu rays)\n", total);

  std::vector<CheckResult> results;
  std::string in_house_for_embree;
  for (const std::string& name : accels) {
    if (!is_in_house(name)) continue;
    if (in_house_for_embree.empty() || in_house_for_embree == ListAccel::kName)
      in_house_for_embree = name;
    if (name != ListAccel::kName)
      results.push_back(cross_check(scene, sets, name, ListAccel::kName, options));
  }
  if (std::find(accels.begin(), accels.end(), EmbreeAccel::kName) != accels.end()) {
    if (in_house_for_embree.empty()) in_house_for_embree = "bvh";
    results.push_back(cross_check(scene, sets, in_house_for_embree, EmbreeAccel::kName, options));
  }

  bool ok = true;
  std::printf("%-8s %-8s %10s %10s %9s  %s\n", "accel", "versus", "rays", "agree", "disagree",
              "verdict");
  nlohmann::json out;
  out["scene"] = a.scene;
  out["rays"] = total;
  out["results"] = nlohmann::json::array();
  for (const CheckResult& r : results) {
    ok = ok && r.passed;
    const double share = r.rays ? 100.0 * double(r.agree) / double(r.rays) : 100.0;
    std::string verdict = r.identical_required ? (r.passed ? "identical" : "DIFFERENT")
                                               : (r.passed ? "agrees" : "DISAGREES");
    char extra[256] = "";
    if (!r.identical_required)
      std::snprintf(extra, sizeof extra,
                    " (%.4f%%; oracle: %llu excused, %llu in-house wrong; |dt| ulps p50 %.0f p99 "
                    "%.0f max %.0f)",
                    share, static_cast<unsigned long long>(r.excused),
                    static_cast<unsigned long long>(r.in_house_wrong), r.dt_ulps_p50, r.dt_ulps_p99,
                    r.dt_ulps_max);
    else if (r.stride > 1)
      std::snprintf(extra, sizeof extra, " (every %zu-th ray: brute force on %u primitives)",
                    r.stride, scene.geometry.bounded_count());
    std::printf("%-8s %-8s %10llu %10llu %9llu  %s%s\n", r.accel.c_str(), r.versus.c_str(),
                static_cast<unsigned long long>(r.rays), static_cast<unsigned long long>(r.agree),
                static_cast<unsigned long long>(r.disagree), verdict.c_str(), extra);
    for (const auto& [cause, n] : r.classified)
      std::printf("    %-22s %llu\n", cause.c_str(), static_cast<unsigned long long>(n));
    nlohmann::json j{
        {"accel", r.accel},
        {"versus", r.versus},
        {"rays", r.rays},
        {"agree", r.agree},
        {"disagree", r.disagree},
        {"classified", r.classified},
        {"oracle",
         {{"rays", r.oracle_rays}, {"excused", r.excused}, {"in_house_wrong", r.in_house_wrong}}},
        {"by_kind", r.disagree_by_kind},
        {"passed", r.passed},
        {"stride", r.stride},
        {"dt_ulps", {{"p50", r.dt_ulps_p50}, {"p99", r.dt_ulps_p99}, {"max", r.dt_ulps_max}}}};
    j["examples"] = nlohmann::json::array();
    for (const Disagreement& d : r.examples) {
      j["examples"].push_back({{"kind", d.kind},
                               {"index", d.index},
                               {"org", {d.ray.org.x, d.ray.org.y, d.ray.org.z}},
                               {"dir", {d.ray.dir.x, d.ray.dir.y, d.ray.dir.z}},
                               {"tmin", d.ray.tmin},
                               {"tmax", d.ray.tmax},
                               {"ours", answer_json(d.ours)},
                               {"theirs", answer_json(d.theirs)},
                               {"cause", d.cause}});
      if (&d - r.examples.data() < 5)
        std::printf("    e.g. %s ray %zu: %s vs %s (%s)\n", d.kind.c_str(), d.index,
                    answer_text(d.ours).c_str(), answer_text(d.theirs).c_str(), d.cause.c_str());
    }
    out["results"].push_back(j);
  }
  if (!a.json.empty()) write_text_file(a.json, out.dump(2) + "\n");
  std::printf("check: %s\n", ok ? "every structure agrees" : "DISAGREEMENT");
  return ok ? kExitOk : kExitInternal;
}

}  // namespace whitted
