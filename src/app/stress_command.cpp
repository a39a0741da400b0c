#include "app/stress_command.h"

#include "app/app.h"
#include "app/stats_json.h"
#include "core/error.h"
#include "stress/stress.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

namespace whitted {

CLI::App* add_stress_command(CLI::App& app, StressArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "stress", "Run the numerical stress suite (NUMERICS.md N1-N19) and print its table");
  cmd->add_option("tests", a.tests, "Tests to run (N1 ... N19; default: all)");
  cmd->add_option("--size", a.size, "quick (CI sizes) or full (the spec's sizes)")
      ->check(CLI::IsMember({"quick", "full"}))
      ->default_val(a.size);
  cmd->add_option("--json", a.json, "Also write every row as JSON to this file");
  cmd->add_option("--images", a.images,
                  "Directory for the image-based tests' pictures, failing pixels marked");
  return cmd;
}

int run_stress(const StressArgs& a) {
  std::vector<const StressTest*> selected;
  for (const StressTest& t : stress_tests()) {
    const bool wanted =
        a.tests.empty() || std::find(a.tests.begin(), a.tests.end(), t.id) != a.tests.end();
    if (wanted) selected.push_back(&t);
  }
  for (const std::string& name : a.tests) {
    const bool known = std::any_of(stress_tests().begin(), stress_tests().end(),
                                   [&](const StressTest& t) { return name == t.id; });
    if (!known) throw InputError("stress: unknown test '" + name + "' (expected N1 ... N19)");
  }
  StressContext ctx;
  ctx.size = a.size == "full" ? StressSize::kFull : StressSize::kQuick;
  if (!a.images.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.images, ec);
    if (ec) throw OutputError("--images " + a.images + ": " + ec.message());
    ctx.image_dir = a.images;
  }
  nlohmann::json tests = nlohmann::json::array();
  for (const StressTest* t : selected) {
    const size_t first = ctx.rows.size();
    const auto start = std::chrono::steady_clock::now();
    t->run(ctx);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "%s %s: %zu rows in %.1f s\n", t->id, t->title, ctx.rows.size() - first,
                 seconds);
    tests.push_back({{"id", t->id}, {"title", t->title}, {"seconds", seconds}});
  }
  std::fputs(format_stress_table(ctx.rows).c_str(), stdout);
  size_t failed = 0, baseline_failures = 0;
  for (const StressRow& r : ctx.rows) {
    if (r.pass()) continue;
    (r.required ? failed : baseline_failures) += 1;
  }
  std::printf("%zu rows: %zu robust-path rows failed; %zu baseline rows (fail*) over threshold\n",
              ctx.rows.size(), failed, baseline_failures);
  if (!a.json.empty()) {
    nlohmann::json rows = nlohmann::json::array();
    for (const StressRow& r : ctx.rows)
      rows.push_back({{"test", r.test},
                      {"variant", r.variant},
                      {"structure", r.structure},
                      {"metric", r.metric},
                      {"measured", r.measured},
                      {"threshold", r.threshold},
                      {"required", r.required},
                      {"pass", r.pass()},
                      {"detail", r.detail}});
    const nlohmann::json doc = {
        {"software", version_string()}, {"size", a.size}, {"tests", tests}, {"rows", rows}};
    write_text_file(a.json, doc.dump(2) + "\n");
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace whitted
