// libFuzzer target: the `render` command line. The bytes are split at NUL into
// arguments after `whitted render`; what CLI11 accepts goes through the same
// checks, scene load and overrides as a real render (prepare_render), and a
// small enough job is rendered, so option combinations reach the renderer.
#include "app/render_command.h"
#include "core/error.h"
#include "fuzz_input.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace {

const std::string& fixture_scene() {
  static const std::string path = [] {
    static const char kScene[] = R"({
      "camera": {"type": "perspective", "eye": [0, 1, 5], "look_at": [0, 0, 0]},
      "image": {"width": 8, "height": 6},
      "materials": {"glass": {"diffuse": [0.1, 0.1, 0.1], "transmissive": [0.9, 0.9, 0.9], "ior": 1.5},
                    "mirror": {"diffuse": [0.2, 0.2, 0.2], "reflective": [0.8, 0.8, 0.8]}},
      "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 1}],
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"},
                  {"type": "sphere", "center": [1.5, 0, -1], "radius": 0.5, "material": "mirror"},
                  {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0]}]})";
    return whitted::fuzz::write_scratch("fixture.json", reinterpret_cast<const uint8_t*>(kScene),
                                        sizeof kScene - 1);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace whitted;
  std::vector<std::string> words{"whitted", "render"};
  std::string word;
  for (size_t i = 0; i < size && words.size() < 64; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word.push_back(static_cast<char>(data[i]));
    }
  }
  if (!word.empty()) words.push_back(word);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());

  CLI::App app{"fuzz"};
  app.require_subcommand(1);
  RenderArgs args;
  add_render_command(app, args);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
    return 0;
  }
  // Any scene path the bytes name is read as the user's file would be (a missing
  // one is an InputError); "@" stands for a small scene with every kind of ray.
  if (args.scene == "@") args.scene = fixture_scene();
  try {
    RenderJob job = prepare_render(args);
    const RenderOptions& o = job.options;
    const int64_t pixels = int64_t{job.scene.image.width} * job.scene.image.height;
    const int64_t per_pixel = o.aa == RenderOptions::Aa::kAdaptive
                                  ? (int64_t{1} << (2 * o.adaptive.depth)) + 4
                                  : job.scene.settings.spp;
    if (pixels * per_pixel * std::max(job.scene.settings.max_depth, 1) <= 20000) {
      job.options.threads = std::min(job.options.threads == 0 ? 2 : job.options.threads, 2);
      (void)render(job.scene, job.options);
    }
  } catch (const InputError&) {
  }
  return 0;
}
