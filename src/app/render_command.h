#pragma once
// `whitted render SCENE -o OUT [options]`.

#include "render/renderer.h"
#include "scene/scene.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace whitted {

inline constexpr double kUnsetExposure = -1e308;

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string accel = default_accelerator();
  std::vector<std::string> accel_opts;  ///< NAME.KEY=VALUE
  std::string embree_spheres;           ///< native | user (shorthand for embree.spheres)
  std::string aov;       ///< comma-separated AOV names: cost, depth, normal, albedo, id, position
  bool aov_png = false;  ///< PNG previews of the surface AOVs beside OUT
  std::string versus;    ///< with --aov cost: the structure to subtract
  std::string stats_path;
  std::string camera;                                  ///< glTF: camera index or name
  int width = 0, height = 0, spp = 0, max_depth = -1;  ///< 0 / -1: keep the scene's
  double min_contribution = -1.0;
  int threads = 0;
  uint64_t seed = 0;
  bool quiet = false;
  std::string progress = "bar";  ///< bar | lines | none
  bool partial = false;          ///< on SIGINT/SIGTERM keep the finished pixels (partial_path)
  bool resume = false;           ///< continue from partial_path(output)
  bool spd_sampling = false;
  std::string aa;  ///< none | uniform | adaptive; empty: uniform at the scene's spp
  double aa_threshold = 0.3;
  int aa_depth = 3;
  bool reference = false;            ///< NUMERICS.md 2.1's reference settings
  std::vector<float> error_color;    ///< R,G,B for NaN/Inf pixels; empty: the scene's
  std::string plan_off;              ///< RenderPlan skips switched off, comma-separated, or "all"
  std::string numerics = "robust";   ///< robust | rtg6 | textbook (NUMERICS.md baselines)
  std::vector<std::string> limits;   ///< NAME=VALUE (scene/limits.h)
  double exposure = kUnsetExposure;  ///< stops; unset: the scene's render.exposure
  std::string tonemap;               ///< PNG display transform; empty: the scene's, else clamp
  std::string default_lights = "camera";  ///< camera | none
  std::string environment;                ///< an equirectangular image seen by escaping rays
  int transmissive_shadows = 0;           ///< 1: on, -1: off (--no-...), 0: the scene's
  std::string command_line;
};

/// Where an interrupted render of `output` keeps its finished pixels:
/// "dir/out.png" -> "dir/out.partial.exr".
std::string partial_path(const std::string& output);

/// Declares the subcommand's options, filling `args` when parsed.
CLI::App* add_render_command(CLI::App& app, RenderArgs& args);

/// A render validated and ready: the scene loaded with every override applied.
struct RenderJob {
  Scene scene;
  RenderOptions options;
  double load_s = 0.0;
};

/// Checks the options, loads the scene and applies the overrides; renders and
/// writes nothing. Throws InputError for anything the user must change.
RenderJob prepare_render(const RenderArgs& args);

/// Runs it; returns the exit code (throws InputError / OutputError for the caller to map).
int run_render(const RenderArgs& args);

}  // namespace whitted
