#include "app/app.h"
#include "app/lab_commands.h"
#include "app/stats_json.h"
#include "app/version.h"
#include "lab/bench.h"
#include "scene/io/load.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

namespace whitted {

namespace {

const char* const kKinds[] = {"camera", "shadow",         "secondary",
                              "random", "camera_packets", "secondary_packets"};

nlohmann::json row_json(const BenchRow& r) {
  nlohmann::json j{{"accel", r.accel},
                   {"build_ms", r.build_ms_median},
                   {"build_ms_min", r.build_ms_min},
                   {"bytes", r.build.bytes},
                   {"bytes_per_prim", r.build.bytes_per_primitive()},
                   {"nodes", r.build.nodes},
                   {"leaves", r.build.leaves},
                   {"max_depth", r.build.max_depth},
                   {"avg_leaf_size", r.build.avg_leaf_size},
                   {"sah_cost", r.build.sah_cost},
                   {"empty_share", r.build.empty_share},
                   {"references", r.build.references},
                   {"stride", r.stride}};
  if (r.embree_medium_build_ms > 0) j["embree_medium_build_ms"] = r.embree_medium_build_ms;
  for (const char* k : kKinds) {
    auto it = r.kinds.find(k);
    if (it == r.kinds.end()) continue;
    const KindTiming& t = it->second;
    j["mrays_per_s"][k] = t.mrays_per_s();
    j["mrays_per_s_best"][k] = t.min_s > 0 ? t.rays / t.min_s * 1e-6 : 0.0;
    j["hits"][k] = t.hits;
    j["nodes_per_ray"][k] = t.nodes_per_ray;
    j["tests_per_ray"][k] = t.tests_per_ray;
  }
  return j;
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, BenchArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "Build time, memory, Mrays/s and per-ray cost of every structure");
  cmd->add_option("scenes", a.scenes, "Scene files")->required();
  cmd->add_option("--accel", a.accel, "Structures: all or a comma-separated list")
      ->default_val(a.accel);
  cmd->add_option("--rays", a.rays, "standard (BENCH_RAYS.md sets) or camera (the scene's camera)")
      ->check(CLI::IsMember({"standard", "camera"}))
      ->default_val(a.rays);
  cmd->add_option("--size", a.size, "Camera rays per side for --rays standard")
      ->check(CLI::Range(16, 4096));
  cmd->add_option("--reps", a.repetitions, "Timed repetitions after a warm-up")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--threads", a.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--json", a.json, "Write the results as JSON");
  cmd->add_option("--csv", a.csv, "Write the results as CSV");
  cmd->add_option("--accel-opt", a.accel_opts, "Structure setting NAME.KEY=VALUE (repeatable)");
  return cmd;
}

int run_bench(const BenchArgs& a) {
  const std::vector<std::string> accels = parse_accelerator_list(a.accel);
  BenchOptions options;
  options.rays = a.rays;
  options.size = a.size;
  options.repetitions = a.repetitions;
  options.threads = a.threads;
  for (const std::string& o : a.accel_opts) options.accel_options.set(o);

  nlohmann::json all = nlohmann::json::array();
  std::ostringstream csv;
  csv << "commit,scene,rays,accel,primitives,build_ms,embree_medium_build_ms,bytes_per_prim,nodes,"
         "leaves,"
         "max_depth,sah_cost,stride";
  for (const char* k : kKinds)
    csv << ',' << k << "_mrays," << k << "_hits," << k << "_nodes_per_ray," << k
        << "_tests_per_ray";
  csv << '\n';
  for (const std::string& path : a.scenes) {
    Scene scene = load_scene(path);
    BenchResult r = run_bench(scene, accels, options);
    std::printf("bench %s: %u primitives, rays:", path.c_str(), scene.geometry.primitive_count());
    for (const auto& [k, n] : r.ray_counts) std::printf(" %s %zu", k.c_str(), n);
    std::printf("\n%-7s %9s %9s %8s | %-29s | %-30s | %s\n", "accel", "build ms", "B/prim", "SAH",
                "Mrays/s cam shadow sec random", "hits camera shadow random",
                "nodes+tests/ray cam random");
    nlohmann::json j{{"scene", path},
                     {"rays", a.rays},
                     {"ray_counts", r.ray_counts},
                     {"commit", WHITTED_GIT_SHA}};
    j["results"] = nlohmann::json::array();
    for (const BenchRow& row : r.rows) {
      auto k = [&](const char* name) -> const KindTiming& { return row.kinds.at(name); };
      std::printf(
          "%-7s %9.1f %9.1f %8.1f | %6.2f %6.2f %6.2f %6.2f   | %9llu %9llu %9llu | %6.1f "
          "%6.1f%s\n",
          row.accel.c_str(), row.build_ms_median, row.build.bytes_per_primitive(),
          row.build.sah_cost, k("camera").mrays_per_s(), k("shadow").mrays_per_s(),
          k("secondary").mrays_per_s(), k("random").mrays_per_s(),
          static_cast<unsigned long long>(k("camera").hits),
          static_cast<unsigned long long>(k("shadow").hits),
          static_cast<unsigned long long>(k("random").hits),
          k("camera").nodes_per_ray + k("camera").tests_per_ray,
          k("random").nodes_per_ray + k("random").tests_per_ray,
          row.stride > 1 ? "  (every n-th ray)" : "");
      std::printf("        in packets of %d: camera %.2f, secondary %.2f Mrays/s\n", kMaxPacket,
                  k("camera_packets").mrays_per_s(), k("secondary_packets").mrays_per_s());
      if (row.embree_medium_build_ms > 0)
        std::printf("        embree MEDIUM build %.1f ms\n", row.embree_medium_build_ms);
      j["results"].push_back(row_json(row));
      csv << WHITTED_GIT_SHA << ',' << path << ',' << a.rays << ',' << row.accel << ','
          << row.build.primitives << ',' << row.build_ms_median << ',' << row.embree_medium_build_ms
          << ',' << row.build.bytes_per_primitive() << ',' << row.build.nodes << ','
          << row.build.leaves << ',' << row.build.max_depth << ',' << row.build.sah_cost << ','
          << row.stride;
      for (const char* kind : kKinds) {
        const KindTiming& t = k(kind);
        csv << ',' << t.mrays_per_s() << ',' << t.hits << ',' << t.nodes_per_ray << ','
            << t.tests_per_ray;
      }
      csv << '\n';
    }
    all.push_back(j);
  }
  if (!a.json.empty())
    write_text_file(a.json, (a.scenes.size() == 1 ? all[0] : all).dump(2) + "\n");
  if (!a.csv.empty()) write_text_file(a.csv, csv.str());
  return kExitOk;
}

}  // namespace whitted
