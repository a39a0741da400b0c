#include "app/render_command.h"

#include "accel/accelerator.h"
#include "app/app.h"
#include "app/interrupt.h"
#include "app/progress.h"
#include "app/stats_json.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output_file.h"
#include "image/heatmap.h"
#include "image/image_io.h"
#include "image/tonemap.h"
#include "render/fingerprint.h"
#include "render/reference.h"
#include "scene/io/load.h"
#include "scene/limits.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

namespace whitted {

namespace {

/// "dir/out.exr" + ".cost.png" -> "dir/out.cost.png".
std::string sibling(const std::string& output, const std::string& suffix) {
  std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

/// The command line as recorded in the image: without --partial and --resume,
/// which change no pixel, so a resumed render writes the same bytes as one
/// never interrupted.
std::string recorded_command_line(const std::string& command_line) {
  std::stringstream in(command_line);
  std::string word, out;
  while (in >> word)
    if (word != "--partial" && word != "--resume") out += (out.empty() ? "" : " ") + word;
  return out;
}

const char* const kSurfaceAovs[] = {"depth", "normal", "albedo", "id", "position"};

/// The surface AOVs asked for, in the documented order; sets `cost`.
std::vector<std::string> surface_aov_names(const std::string& list, bool& cost) {
  std::stringstream ss(list);
  std::string item;
  std::set<std::string> asked;
  while (std::getline(ss, item, ',')) {
    if (item == "cost") {
      cost = true;
      continue;
    }
    if (std::find(std::begin(kSurfaceAovs), std::end(kSurfaceAovs), item) == std::end(kSurfaceAovs))
      throw InputError("--aov: unknown AOV '" + item +
                       "' (expected: cost, depth, normal, albedo, id, position)");
    asked.insert(item);
  }
  std::vector<std::string> out;
  for (const char* name : kSurfaceAovs)
    if (asked.count(name)) out.push_back(name);
  return out;
}

/// EXR channels of the surface AOVs (OpenEXR's names where it has them: Z, N, P).
void add_surface_aovs(const RenderResult& r, const std::vector<std::string>& names,
                      std::deque<std::vector<float>>& planes, std::vector<NamedChannel>& out) {
  const RenderResult::SurfaceAovs& s = r.surface;
  auto plane = [&](const std::string& channel, auto value) {
    std::vector<float> p(s.depth.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = value(i);
    planes.push_back(std::move(p));
    out.push_back({channel, &planes.back()});
  };
  for (const std::string& n : names) {
    if (n == "depth") plane("Z", [&](size_t i) { return s.depth[i]; });
    if (n == "id") plane("id", [&](size_t i) { return s.object[i]; });
    for (int k = 0; k < 3; ++k) {
      const char* axis[] = {"X", "Y", "Z"};
      const char* rgb[] = {"R", "G", "B"};
      if (n == "normal")
        plane(std::string("N.") + axis[k], [&](size_t i) { return s.normal[i][k]; });
      if (n == "position")
        plane(std::string("P.") + axis[k], [&](size_t i) { return s.position[i][k]; });
      if (n == "albedo")
        plane(std::string("albedo.") + rgb[k], [&](size_t i) { return s.albedo[i][k]; });
    }
  }
}

/// PNG previews: depth as 1 - (z - near) / (far - near) over the covered pixels,
/// normals as 0.5 + 0.5 n, albedo sRGB-encoded, ids in distinct colours,
/// positions scaled into the covered pixels' bounds.
void write_surface_previews(const std::string& output, const RenderResult& r,
                            const std::vector<std::string>& names, int w, int h) {
  const RenderResult::SurfaceAovs& s = r.surface;
  const size_t n = static_cast<size_t>(w) * h;
  float near = kInfinity, far = 0.f;
  Vec3 lo(kInfinity), hi(-kInfinity);
  for (size_t i = 0; i < n; ++i)
    if (s.depth[i] < kInfinity) {
      near = std::min(near, s.depth[i]);
      far = std::max(far, s.depth[i]);
      lo = glm::min(lo, s.position[i]);
      hi = glm::max(hi, s.position[i]);
    }
  for (const std::string& name : names) {
    std::vector<float> px(n * 3, 0.f);
    for (size_t i = 0; i < n; ++i) {
      if (!(s.depth[i] < kInfinity)) continue;
      Vec3 c(0.f);
      if (name == "depth") c = Vec3(far > near ? 1.f - (s.depth[i] - near) / (far - near) : 1.f);
      if (name == "normal") c = 0.5f + 0.5f * s.normal[i];
      if (name == "albedo")
        c = Vec3(linear_to_srgb(s.albedo[i].r), linear_to_srgb(s.albedo[i].g),
                 linear_to_srgb(s.albedo[i].b));
      if (name == "position") c = (s.position[i] - lo) / glm::max(hi - lo, Vec3(1e-30f));
      if (name == "id") {
        // A fixed hash of the index, so an object keeps its colour between renders.
        uint32_t x = static_cast<uint32_t>(s.object[i]) * 2654435761u;
        x ^= x >> 15;
        c = Vec3(float(x & 255u), float((x >> 8) & 255u), float((x >> 16) & 255u)) / 255.f;
      }
      for (int k = 0; k < 3; ++k) px[i * 3 + k] = c[k];
    }
    write_raw_image(sibling(output, "." + name + ".png"), w, h, 3, px, {"R", "G", "B"});
  }
}

std::string lower_extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// Warns when more than 5 % of the pixels the camera sees come out of the PNG
/// display transform at full white in some channel.
void warn_if_clipped(const RenderResult& result, Tonemap op) {
  const Film& f = result.film;
  const size_t n = static_cast<size_t>(f.width) * f.height;
  size_t covered = 0, clipped = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!result.covered.empty() && !result.covered[i]) continue;
    ++covered;
    const Color c = tonemap(Color(f.rgb[3 * i], f.rgb[3 * i + 1], f.rgb[3 * i + 2]), op);
    if (max_component(c) >= 254.5f / 255.f) ++clipped;
  }
  if (covered > 0 && clipped * 20 > covered)
    std::fprintf(stderr,
                 "warning: %.1f %% of the covered pixels clip to white in 8-bit output; lower "
                 "--exposure or choose a --tonemap\n",
                 100.0 * static_cast<double>(clipped) / static_cast<double>(covered));
}

}  // namespace

std::string partial_path(const std::string& output) {
  return sibling(output, ".partial.exr");
}

CLI::App* add_render_command(CLI::App& app, RenderArgs& a) {
  CLI::App* cmd =
      app.add_subcommand("render", "Render a scene to an EXR (linear) or PNG (sRGB) image");
  cmd->add_option("scene", a.scene, "Scene file (.json, .gltf, .glb, .nff, .obj, .ply)")
      ->required();
  cmd->add_option("-o,--output", a.output, "Output image (.exr or .png)")->required();
  // Ranges here are only what the types hold; the limits (--limit) are checked
  // once all options are known.
  cmd->add_option("--width", a.width, "Image width in pixels (overrides the scene)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--height", a.height, "Image height in pixels (overrides the scene)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--camera", a.camera,
                  "glTF: which camera, by depth-first index (from 0) or node/camera name");
  cmd->add_option("--spp", a.spp, "Samples per pixel, stratified")->check(CLI::PositiveNumber);
  cmd->add_option("--max-depth", a.max_depth, "Maximum ray depth (camera rays have depth 1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--limit", a.limits,
                  "Raise or lower a limit on what the scene and options may ask for, NAME=N "
                  "(repeatable): " +
                      Limits::describe());
  cmd->add_option("--min-contribution", a.min_contribution,
                  "Skip secondary rays whose path weight is below this")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--accel", a.accel,
                  "Acceleration structure: list, bvh, bvh4, bvh8, kdtree, octree, grid or embree "
                  "(default: bvh8 where the CPU has AVX2, else bvh4)")
      ->default_val(a.accel);
  cmd->add_option("--accel-opt", a.accel_opts,
                  "Structure setting NAME.KEY=VALUE, e.g. bvh.bins=32 (repeatable)");
  cmd->add_option("--embree-spheres", a.embree_spheres,
                  "Embree spheres: native (its own primitive) or user (ours)")
      ->check(CLI::IsMember({"native", "user"}));
  cmd->add_option("--aov", a.aov,
                  "Extra EXR channels, comma-separated: cost (nodes visited + primitive tests "
                  "per pixel), depth (Z), normal (N.X N.Y N.Z), albedo (albedo.R/G/B), id "
                  "(object index), position (P.X P.Y P.Z)");
  cmd->add_flag("--aov-png", a.aov_png,
                "Also write PNG previews of the surface AOVs: OUT.depth.png, OUT.normal.png, ...");
  cmd->add_option("--versus", a.versus,
                  "With --aov cost: also write the cost difference against this structure");
  cmd->add_option("--threads", a.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--seed", a.seed, "Seed of the sample positions");
  cmd->add_option("--stats", a.stats_path, "Write render statistics as JSON to this file");
  cmd->add_flag("--spd-sampling", a.spd_sampling,
                "Trace the SPD's (w+1) x (h+1) pixel-corner rays and average four per pixel");
  cmd->add_option("--aa", a.aa,
                  "Anti-aliasing: none (one ray through each pixel centre), uniform (--spp "
                  "stratified samples) or adaptive (POV-Ray method 2 from the pixel corners)")
      ->check(CLI::IsMember({"none", "uniform", "adaptive"}));
  cmd->add_option("--aa-threshold", a.aa_threshold,
                  "Adaptive: split a square whose corner samples differ by more than this "
                  "(summed |dR|+|dG|+|dB| of the values clamped to [0,1])")
      ->check(CLI::Range(0.0, 3.0))
      ->default_val(a.aa_threshold);
  cmd->add_option("--aa-depth", a.aa_depth,
                  "Adaptive: the deepest split; at most (2^D+1)^2 samples per pixel")
      ->check(CLI::Range(0, kMaxAaDepth))
      ->default_val(a.aa_depth);
  cmd->add_flag("--reference", a.reference,
                "Render the high-quality reference of NUMERICS.md 2.1: robust numerics, depth 32, "
                "no contribution cutoff, 16 x 16 stratified samples per pixel");
  cmd->add_option("--error-color", a.error_color,
                  "R,G,B written instead of a NaN or infinite pixel (default: the scene's "
                  "render.error_color, magenta)")
      ->expected(3)
      ->delimiter(',');
  cmd->add_option("--plan-off", a.plan_off,
                  "Switch RenderPlan skips off to measure them: shadow-rays, back-lights, "
                  "reflection, refraction, brute-force, shadow-cache, fog, or all "
                  "(comma-separated)");
  cmd->add_option("--numerics", a.numerics,
                  "Intersection and spawn arithmetic: robust (default), rtg6 (integer-ulp "
                  "offsets) or textbook (Moller-Trumbore, naive sphere, fixed 1e-4 epsilon)")
      ->check(CLI::IsMember({"robust", "rtg6", "textbook"}))
      ->default_val(a.numerics);
  cmd->add_option("--exposure", a.exposure,
                  "Exposure in stops: the image is scaled by 2^EV (EXR too); default the "
                  "scene's render.exposure, else 0")
      ->check(CLI::Range(-64.0, 64.0));
  cmd->add_flag("--transmissive-shadows,!--no-transmissive-shadows", a.transmissive_shadows,
                "Shadow rays pass transmissive objects, filtered by each interface's colour and "
                "absorbed inside media (Whitted's filtered shadows, no caustics), for any scene "
                "format; default the scene's render.transmissive_shadows, else off");
  cmd->add_option("--tonemap", a.tonemap,
                  "PNG display transform: " + tonemap_names() +
                      " (default: pbr-neutral for glTF files, as glTF viewers; else the "
                      "scene's render.tonemap, else clamp)")
      ->check(CLI::IsMember({"clamp", "reinhard", "aces", "agx", "pbr-neutral"}));
  cmd->add_option("--default-lights", a.default_lights,
                  "For glTF, OBJ and PLY files without lights: camera (a headlight, a key "
                  "light placed from the camera, and ambient) or none")
      ->check(CLI::IsMember({"camera", "none"}))
      ->default_val(a.default_lights);
  cmd->add_option("--environment", a.environment,
                  "An equirectangular image (EXR, HDR, PNG, ...) seen by rays that leave the "
                  "scene (camera, reflection, refraction), replacing render.environment");
  cmd->add_flag("-q,--quiet", a.quiet, "No progress bar and no summary line");
  cmd->add_option("--progress", a.progress,
                  "Progress on stderr: bar (on a terminal), lines ('rendering: 12/300' per "
                  "percent, for scripts) or none")
      ->check(CLI::IsMember({"bar", "lines", "none"}))
      ->default_val(a.progress);
  cmd->add_flag("--partial", a.partial,
                "On SIGINT/SIGTERM, write the finished tiles to OUT's partial image "
                "(out.partial.exr) before exiting 130/143");
  cmd->add_flag("--resume", a.resume,
                "Continue the render of OUT's partial image (same scene and options, checked "
                "by fingerprint); writes OUT and removes the partial image");
  return cmd;
}

RenderJob prepare_render(const RenderArgs& a) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  if (!is_supported_output(a.output))
    throw InputError("-o " + a.output + ": unsupported output format (expected .exr or .png)");
  parse_accelerator_list(a.accel);  // throws the listing error for an unknown name
  if (a.accel.find(',') != std::string::npos)
    throw InputError("--accel: render takes one structure");
  AccelOptions accel_options;
  for (const std::string& o : a.accel_opts) accel_options.set(o);
  accel_options.reject_other_structures(a.accel);
  if (!a.embree_spheres.empty() && a.accel != EmbreeAccel::kName)
    throw InputError("--embree-spheres: the render uses " + a.accel +
                     ", not embree (add --accel embree)");
  if (!a.embree_spheres.empty()) accel_options.set("embree", "spheres", a.embree_spheres);
  bool cost = false;
  const std::vector<std::string> surface = surface_aov_names(a.aov, cost);
  if (!surface.empty() && (a.spd_sampling || a.aa == "adaptive"))
    throw InputError("--aov " + surface.front() +
                     ": needs uniform sampling (not --aa adaptive or --spd-sampling)");
  if (a.aov_png && surface.empty())
    throw InputError("--aov-png: needs a surface AOV (--aov depth,normal,albedo,id,position)");
  if (!a.versus.empty()) {
    if (!cost) throw InputError("--versus: needs --aov cost");
    parse_accelerator_list(a.versus);
  }

  const PlanSwitches plan_switches = PlanSwitches::parse_off(a.plan_off);
  if (a.spd_sampling && a.spp > 0)
    throw InputError("--spd-sampling: traces one ray per pixel corner; do not combine with --spp");
  if (a.spd_sampling && !a.aa.empty())
    throw InputError("--spd-sampling: is adaptive sampling at depth 0; do not combine with --aa");
  if ((a.aa == "none" || a.aa == "adaptive") && a.spp > 0)
    throw InputError("--spp: only applies to --aa uniform (got --aa " + a.aa + ")");
  if (a.reference) {
    const char* fixed = !a.aa.empty()             ? "--aa"
                        : a.spp > 0               ? "--spp"
                        : a.max_depth >= 0        ? "--max-depth"
                        : a.min_contribution >= 0 ? "--min-contribution"
                        : a.numerics != "robust"  ? "--numerics"
                        : a.spd_sampling          ? "--spd-sampling"
                                                  : nullptr;
    if (fixed)
      throw InputError(std::string("--reference: sets ") + fixed +
                       " itself (NUMERICS.md 2.1); do not combine them");
  }
  LoadOptions load_options;
  for (const std::string& l : a.limits) load_options.limits.set(l);
  const Limits& limits = load_options.limits;
  if (a.width > limits.image_size || a.height > limits.image_size)
    throw InputError("--width/--height: more than " + std::to_string(limits.image_size) +
                     " pixels (the limit image-size; raise it with --limit image-size=N)");
  if (a.spp > limits.spp)
    throw InputError("--spp: more than " + std::to_string(limits.spp) +
                     " samples per pixel (the limit spp; raise it with --limit spp=N)");
  if (a.max_depth > limits.depth)
    throw InputError("--max-depth: deeper than " + std::to_string(limits.depth) +
                     " (the limit depth; raise it with --limit depth=N)");
  load_options.camera = a.camera;
  load_options.default_lights = a.default_lights != "none";
  Scene scene = load_scene(a.scene, load_options);
  if (a.exposure != kUnsetExposure) scene.settings.exposure = a.exposure;
  if (a.transmissive_shadows != 0) scene.settings.transmissive_shadows = a.transmissive_shadows > 0;
  if (!a.tonemap.empty()) scene.settings.tonemap = a.tonemap;
  if (!a.environment.empty()) {
    try {
      check_input_file(a.environment, limits.file_bytes());
    } catch (const InputError& e) {
      throw InputError(std::string("--environment ") + e.what());
    }
    scene.textures.push_back(environment_texture(a.environment, "--environment"));
    scene.settings.environment.texture = static_cast<int32_t>(scene.textures.size() - 1);
  }
  for (const std::string& w : scene.warnings.messages)
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (a.width > 0) scene.image.width = a.width;
  if (a.height > 0) scene.image.height = a.height;
  if (a.spp > 0) scene.settings.spp = a.spp;
  scene.settings.max_texture_size = limits.texture_size;
  scene.settings.max_rays_per_sample = limits.rays_per_sample;
  if (a.aa == "none") scene.settings.spp = 1;
  if (!a.error_color.empty()) {
    for (float c : a.error_color)
      if (!std::isfinite(c) || c < 0.f)
        throw InputError("--error-color: expected three finite non-negative numbers");
    scene.settings.error_color = Color(a.error_color[0], a.error_color[1], a.error_color[2]);
  }
  if (a.reference) use_reference_settings(scene);
  scene.geometry.numerics = parse_numerics(a.numerics).value_or(Numerics::kRobust);
  if (a.spd_sampling) scene.settings.spd_ray_tree = true;
  if (a.max_depth >= 0) scene.settings.max_depth = a.max_depth;
  if (a.min_contribution >= 0)
    scene.settings.min_contribution = static_cast<float>(a.min_contribution);

  const std::string film = limits.check_film(scene.image.width, scene.image.height,
                                             a.spd_sampling || a.aa == "adaptive", cost);
  if (!film.empty())
    throw InputError((a.width > 0 || a.height > 0 ? "--width/--height: " : a.scene + ": ") + film);

  RenderJob job;
  job.load_s = std::chrono::duration<double>(clock::now() - t_start).count();
  RenderOptions& options = job.options;
  options.accel = a.accel;
  options.accel_options = accel_options;
  options.cost = cost;
  options.surface_aovs = !surface.empty();
  if (a.spd_sampling || a.aa == "adaptive") {
    options.aa = RenderOptions::Aa::kAdaptive;
    options.adaptive = {static_cast<float>(a.aa_threshold), a.spd_sampling ? 0 : a.aa_depth};
  }
  options.plan = plan_switches;
  options.threads = a.threads;
  options.seed = a.seed;
  job.scene = std::move(scene);
  return job;
}

namespace {

/// Two outputs that do not exist yet but would be the same file.
bool same_place(const std::string& a, const std::string& b) {
  std::error_code ec;
  const auto pa = std::filesystem::absolute(resolve_output(a).path, ec).lexically_normal();
  const auto pb = std::filesystem::absolute(resolve_output(b).path, ec).lexically_normal();
  return pa == pb;
}

/// Every output of the run, checked before anything is traced: images go only
/// to regular files or new paths, no output may name an input of the run (the
/// scene, an include, a mesh, a texture, ...), and --partial replaces only a
/// partial image of ours.
void check_outputs(const RenderArgs& a, const Scene& scene, bool cost) {
  std::vector<std::pair<std::string, std::string>> outputs;  // option, path
  outputs.emplace_back("-o", a.output);
  if (cost) {
    outputs.emplace_back("-o (cost heatmap)", sibling(a.output, ".cost.png"));
    if (!a.versus.empty())
      outputs.emplace_back("-o (cost difference)",
                           sibling(a.output, ".cost-vs-" + a.versus + ".png"));
  }
  for (const auto& [option, path] : outputs) check_image_output(path, option);
  const std::string partial = partial_path(a.output);
  if (a.partial || a.resume) {
    check_image_output(partial, "--partial");
    outputs.emplace_back("--partial", partial);
  }
  if (!a.stats_path.empty()) {
    try {
      resolve_output(a.stats_path);
    } catch (const OutputError& e) {
      throw InputError(std::string("--stats ") + e.what());
    }
    outputs.emplace_back("--stats", a.stats_path);
  }
  std::vector<std::string> inputs = scene.inputs;
  inputs.push_back(a.scene);
  if (!a.environment.empty()) inputs.push_back(a.environment);
  for (const auto& [option, path] : outputs) {
    for (const std::string& input : inputs)
      if (same_file(path, input))
        throw InputError(option + " " + path + ": is an input of this render ('" + input +
                         "'); choose another output (nothing was written)");
    for (const auto& [other_option, other] : outputs)
      if (&other != &path && (same_file(path, other) || same_place(path, other)))
        throw InputError(option + " " + path + " and " + other_option + " " + other +
                         ": the same file");
  }
  if (a.partial && !a.resume) {
    std::error_code ec;
    if (std::filesystem::symlink_status(partial, ec).type() !=
            std::filesystem::file_type::not_found &&
        !is_partial_image(partial))
      throw InputError("--partial: " + partial +
                       " exists and is not a partial image of whitted render --partial; "
                       "it is not replaced (move it away)");
  }
}

}  // namespace

int run_render(const RenderArgs& a) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  RenderJob job = prepare_render(a);
  const Scene& scene = job.scene;
  RenderOptions& options = job.options;
  const bool cost = options.cost;
  const double load_s = job.load_s;

  if ((a.partial || a.resume) && (cost || options.surface_aovs))
    throw InputError("--partial/--resume: not with --aov (the partial image keeps colour only)");
  check_outputs(a, scene, cost);
  const std::string partial = partial_path(a.output);
  const std::string fingerprint = fingerprint_hex(render_fingerprint(scene, options));
  PartialImage resumed;
  if (a.resume) {
    std::error_code ec;
    if (!std::filesystem::exists(partial, ec))
      throw InputError("--resume: no partial image '" + partial +
                       "' (an interrupted render with --partial writes it)");
    resumed = read_partial_image(partial);
    if (resumed.fingerprint != fingerprint || resumed.film.width != scene.image.width ||
        resumed.film.height != scene.image.height)
      throw InputError(partial +
                       ": is the partial image of a different scene or different "
                       "options (fingerprint " +
                       resumed.fingerprint + ", this render " + fingerprint +
                       "); render without --resume");
    options.resume_film = &resumed.film;
    options.resume_done = &resumed.done;
  }

  ProgressBar bar("rendering", a.quiet || a.progress == "none" ? ProgressBar::Style::kNone
                               : a.progress == "lines"         ? ProgressBar::Style::kLines
                                                               : ProgressBar::Style::kBar);
  options.progress = [&bar](int done, int total) { bar.update(done, total); };
  // Only the tile loop stops cooperatively (keeping finished tiles); a signal
  // while loading or writing ends the run at once (app/interrupt.h).
  std::optional<CooperativeInterrupts> interrupts(std::in_place);
  options.stop = &interrupts->requested();
  options.before_tiles = [&interrupts] { interrupts->begin(); };
  RenderResult result = render(scene, options);
  options.stop = nullptr;
  options.before_tiles = nullptr;
  interrupts.reset();  // first, so that no signal can fall between the read and the end
  const int stop_signal = CooperativeInterrupts::last_signal();
  bar.finish();
  if (result.stopped || stop_signal != 0) {
    const size_t finished =
        static_cast<size_t>(std::count(result.done.begin(), result.done.end(), uint8_t{1}));
    if (a.partial || a.resume) {
      write_partial_image(partial, {result.film, result.done, fingerprint, a.output});
      std::fprintf(stderr,
                   "whitted: interrupted (signal %d): %zu of %zu pixels finished, kept in %s; "
                   "continue with --resume. %s was not written.\n",
                   stop_signal, finished, result.done.size(), partial.c_str(), a.output.c_str());
    } else {
      std::fprintf(stderr,
                   "whitted: interrupted (signal %d): %zu of %zu pixels finished; nothing "
                   "written (--partial keeps them)\n",
                   stop_signal, finished, result.done.size());
    }
    return 128 + stop_signal;
  }
  if (result.counters.samples_cut > 0)
    std::fprintf(
        stderr,
        "warning: %llu camera sample(s) met the ray budget (the limit rays-per-sample=%lld "
        "reflection and refraction rays); their deeper rays were cut (raise it with "
        "--limit rays-per-sample=N, or set render.min_contribution)\n",
        static_cast<unsigned long long>(result.counters.samples_cut),
        static_cast<long long>(scene.settings.max_rays_per_sample));
  if (result.nonfinite_pixels > 0) {
    const Color e = scene.settings.error_color;
    std::fprintf(stderr,
                 "warning: %llu pixel(s) had NaN or infinite radiance (first at x=%d, y=%d); "
                 "written as the error colour [%g, %g, %g]\n",
                 static_cast<unsigned long long>(result.nonfinite_pixels), result.first_nonfinite_x,
                 result.first_nonfinite_y, double(e.r), double(e.g), double(e.b));
  }

  ImageMetadata meta;
  meta.software = version_string();
  meta.command_line = recorded_command_line(a.command_line);
  meta.scene = a.scene;
  meta.accelerator = result.plan.accel;
  meta.camera = scene.camera.type == CameraType::kPerspective ? "perspective" : "orthographic";
  meta.spp = scene.settings.spp;
  meta.max_depth = scene.settings.max_depth;
  meta.threads = a.threads;
  meta.seed = a.seed;
  meta.render_time_s = result.render_s;
  meta.build_time_ms = result.build_s * 1e3;
  meta.rays_traced = result.counters.total();
  meta.exposure_ev = scene.settings.exposure;
  meta.tonemap = parse_tonemap(scene.settings.tonemap).value_or(Tonemap::kClamp);
  if (scene.settings.exposure != 0.0) {
    const float scale = static_cast<float>(std::exp2(scene.settings.exposure));
    for (float& v : result.film.rgb) v *= scale;
  }
  if (lower_extension_of(a.output) == ".png") warn_if_clipped(result, meta.tonemap);
  std::vector<NamedChannel> aovs;
  std::vector<float> versus_cost, cost_diff;
  if (cost) {
    write_image(sibling(a.output, ".cost.png"),
                cost_heatmap(result.cost, scene.image.width, scene.image.height), meta);
    aovs.push_back({"cost", &result.cost});
    if (!a.versus.empty()) {
      RenderOptions other = options;
      other.accel = a.versus;
      other.progress = nullptr;
      versus_cost = render(scene, other).cost;
      cost_diff.resize(result.cost.size());
      for (size_t i = 0; i < cost_diff.size(); ++i) cost_diff[i] = result.cost[i] - versus_cost[i];
      write_image(sibling(a.output, ".cost-vs-" + a.versus + ".png"),
                  difference_heatmap(cost_diff, scene.image.width, scene.image.height), meta);
      aovs.push_back({"cost." + a.versus, &versus_cost});
      aovs.push_back({"cost_diff", &cost_diff});
    }
  }
  bool dummy_cost = false;
  const std::vector<std::string> surface = surface_aov_names(a.aov, dummy_cost);
  std::deque<std::vector<float>> planes;  // a deque: the channels point into it
  add_surface_aovs(result, surface, planes, aovs);
  if (a.aov_png)
    write_surface_previews(a.output, result, surface, scene.image.width, scene.image.height);
  write_image(a.output, result.film, meta, aovs);
  if (a.partial || a.resume) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);  // finished: the partial image is obsolete
  }

  RenderTimes times{load_s, result.build_s, result.render_s,
                    std::chrono::duration<double>(clock::now() - t_start).count()};
  if (!a.stats_path.empty())
    write_text_file(a.stats_path, render_stats_json(a.scene, scene, result, times));
  if (!a.quiet) {
    const RayCounters& c = result.counters;
    char sampling[96];
    if (options.aa == RenderOptions::Aa::kAdaptive)
      std::snprintf(
          sampling, sizeof sampling, "aa=adaptive(%g, depth %d, %.2f samples/pixel)",
          double(options.adaptive.threshold), options.adaptive.depth,
          double(c.of(RayKind::kCamera)) / (double(scene.image.width) * scene.image.height));
    else
      std::snprintf(sampling, sizeof sampling, "spp=%d", scene.settings.spp);
    std::printf(
        "rendered %dx%d %s accel=%s in %.3f s (build %.3f s): %llu rays (camera %llu, shadow "
        "%llu, reflection %llu, refraction %llu), %.2f Mrays/s -> %s\n",
        scene.image.width, scene.image.height, sampling, result.plan.accel.c_str(), result.render_s,
        result.build_s, static_cast<unsigned long long>(c.total()),
        static_cast<unsigned long long>(c.of(RayKind::kCamera)),
        static_cast<unsigned long long>(c.of(RayKind::kShadow)),
        static_cast<unsigned long long>(c.of(RayKind::kReflection)),
        static_cast<unsigned long long>(c.of(RayKind::kRefraction)), mrays_per_second(result),
        a.output.c_str());
    if (!a.stats_path.empty()) std::printf("plan:\n%s", result.plan.describe().c_str());
  }
  return kExitOk;
}

}  // namespace whitted
