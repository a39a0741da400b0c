#include "app/sweep_command.h"

#include "app/app.h"
#include "app/stats_json.h"
#include "core/error.h"
#include "image/compare.h"
#include "image/image_io.h"
#include "image/plot.h"
#include "lab/sweep.h"
#include "render/reference.h"
#include "scene/io/load.h"
#include "scene/limits.h"

#include <cstdio>

namespace whitted {

CLI::App* add_sweep_command(CLI::App& app, SweepArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Render a scene over a grid of quality knobs: time against error, Pareto frontier");
  cmd->add_option("scene", a.scene, "Scene file")->required();
  cmd->add_option("--reference", a.reference,
                  "Reference image (linear EXR, same size); default: render NUMERICS.md 2.1's");
  cmd->add_option("--save-reference", a.save_reference, "Write the rendered reference here (.exr)");
  cmd->add_option("--knobs", a.knobs,
                  "Axis NAME=V1,V2,...: aa (none, uniform:SPP, adaptive:THRESHOLD:DEPTH), depth, "
                  "cutoff, accel, numerics (repeatable; default: NUMERICS.md 2.3's axes)");
  cmd->add_option("--grid", a.grid, "axes (each axis alone around the default) or product")
      ->check(CLI::IsMember({"axes", "product"}))
      ->default_val(a.grid);
  cmd->add_option("--csv", a.csv, "Write every setting's times and errors as CSV");
  cmd->add_option("--plot", a.plot, "Write a log-log PNG of time against error, frontier drawn");
  cmd->add_option("--metric", a.metric, "Error on the plot and frontier: flip, rmse or relmse")
      ->check(CLI::IsMember({"flip", "rmse", "relmse"}))
      ->default_val(a.metric);
  cmd->add_option("--target-error", a.target_error,
                  "Print the fastest frontier setting whose error is at most this")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--repeats", a.repeats, "Renders per setting (the median time is kept)")
      ->check(CLI::Range(1, 100))
      ->default_val(a.repeats);
  cmd->add_option("--threads", a.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--width", a.width, "Image width (overrides the scene)")
      ->check(CLI::Range(1, static_cast<int>(Limits{}.image_size)));
  cmd->add_option("--height", a.height, "Image height (overrides the scene)")
      ->check(CLI::Range(1, static_cast<int>(Limits{}.image_size)));
  cmd->add_flag("-q,--quiet", a.quiet, "Only the summary lines");
  return cmd;
}

int run_sweep(const SweepArgs& a) {
  // Everything the command line can get wrong is checked before any rendering.
  std::vector<SweepAxis> axes;
  for (const std::string& k : a.knobs) axes.push_back(parse_axis(k));
  const SweepMetric metric = parse_sweep_metric(a.metric);
  for (const std::string* out : {&a.csv, &a.plot, &a.save_reference})
    if (!out->empty() && std::filesystem::path(*out).has_parent_path() &&
        !std::filesystem::is_directory(std::filesystem::path(*out).parent_path()))
      throw OutputError(*out + ": no such directory");
  if (!a.plot.empty() && std::filesystem::path(a.plot).extension() != ".png")
    throw InputError("--plot " + a.plot + ": expected a .png file");
  if (!a.save_reference.empty() && !is_supported_output(a.save_reference))
    throw InputError("--save-reference " + a.save_reference + ": expected .exr or .png");
  const std::vector<SweepSetting> settings = sweep_settings(axes, a.grid == "product");

  Scene scene = load_scene(a.scene);
  for (const std::string& w : scene.warnings.messages)
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (a.width > 0) scene.image.width = a.width;
  if (a.height > 0) scene.image.height = a.height;
  const int w = scene.image.width, h = scene.image.height;

  std::vector<float> reference;
  if (!a.reference.empty()) {
    const ImageData ref = read_image(a.reference);
    if (ref.width != w || ref.height != h)
      throw InputError("--reference " + a.reference + ": " + std::to_string(ref.width) + " x " +
                       std::to_string(ref.height) + ", but the sweep renders " + std::to_string(w) +
                       " x " + std::to_string(h));
    reference = linear_rgb(ref);
  } else {
    if (!a.quiet) std::fprintf(stderr, "rendering the reference (256 spp, depth 32, no cutoff)\n");
    reference = render_reference(scene, a.threads);
    if (!a.save_reference.empty()) {
      Film film(w, h);
      film.rgb = reference;
      ImageMetadata meta;
      meta.software = version_string();
      meta.command_line = a.command_line;
      meta.scene = a.scene;
      meta.spp = kReferenceSpp;
      meta.max_depth = kReferenceDepth;
      write_image(a.save_reference, film, meta);
    }
  }

  std::vector<SweepResult> results;
  for (size_t i = 0; i < settings.size(); ++i) {
    results.push_back(run_sweep_setting(scene, settings[i], reference, a.repeats, a.threads));
    const SweepResult& r = results.back();
    if (!a.quiet)
      std::fprintf(stderr, "[%zu/%zu] %-40s %8.4f s  FLIP %.5f  RMSE %.3g  relMSE %.3g\n", i + 1,
                   settings.size(), r.setting.label().c_str(), r.render_s, r.error.flip_mean,
                   r.error.rmse, r.error.rel_mse);
  }
  mark_frontier(results, metric);

  if (!a.csv.empty()) write_text_file(a.csv, sweep_csv(a.scene, results));
  if (!a.plot.empty()) {
    std::vector<PlotPoint> points;
    for (const SweepResult& r : results)
      points.push_back(
          {r.render_s, metric_of(r.error, metric), r.setting.label(), r.frontier, !r.robust});
    const bool labelled =
        write_pareto_plot(a.plot, points,
                          {std::filesystem::path(a.scene).filename().string() + " (" +
                               std::to_string(w) + "x" + std::to_string(h) + ")",
                           "render time (s, median of " + std::to_string(a.repeats) + ")",
                           sweep_metric_name(metric)});
    if (!labelled)
      std::fprintf(stderr, "warning: --plot: no DejaVu Sans font found; the plot has no text\n");
  }

  std::printf("%-44s %10s %12s %10s %10s %8s  %s\n", "setting", "render_s", "rays", "FLIP",
              "relMSE", "PSNR", "frontier");
  for (const SweepResult& r : results)
    std::printf("%-44s %10.4f %12llu %10.5f %10.3g %8.2f  %s\n", r.setting.label().c_str(),
                r.render_s, static_cast<unsigned long long>(r.rays), r.error.flip_mean,
                r.error.rel_mse, r.error.psnr,
                r.frontier ? "*" : (r.robust ? "" : "excluded (not robust)"));
  if (a.target_error >= 0) {
    const SweepResult* best = fastest_within(results, metric, a.target_error);
    if (!best) {
      std::printf("no frontier setting reaches %s <= %g\n", sweep_metric_name(metric),
                  a.target_error);
      return kExitInternal;
    }
    std::printf("fastest within %s <= %g: %s (%.4f s, %s %.5g)\n", sweep_metric_name(metric),
                a.target_error, best->setting.label().c_str(), best->render_s,
                sweep_metric_name(metric), metric_of(best->error, metric));
  }
  return kExitOk;
}

}  // namespace whitted
