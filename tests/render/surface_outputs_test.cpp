// The surface AOVs (depth, normal, albedo, id, position) and the environment
// image, on scenes whose answers are known in closed form.

#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace whitted {
namespace {

// An orthographic camera on +z looking at a unit sphere of colour (0.8, 0.6, 0.4) at
// the origin, placed 1000 units from the floating origin's reference frame so
// that positions are checked in world coordinates, and a second sphere.
const char* kSpheres = R"({
  "camera": {"type": "orthographic", "eye": [1000, 0, 5], "look_at": [1000, 0, 0], "up": [0, 1, 0], "height": 4},
  "image": {"width": 32, "height": 32},
  "materials": {"m": {"diffuse": [0.8, 0.6, 0.4]}, "n": {"diffuse": [0.1, 0.2, 0.3]}},
  "lights": [{"type": "directional", "direction": [0, 0, -1]}],
  "objects": [{"type": "sphere", "center": [1000, 0, 0], "radius": 1, "material": "m"},
              {"type": "sphere", "center": [1001.5, 1.5, 0], "radius": 0.4, "material": "n"}]})";

RenderResult render_aovs(const Scene& s, int threads, int spp = 1) {
  Scene scene = s;
  scene.settings.spp = spp;
  RenderOptions o;
  o.surface_aovs = true;
  o.threads = threads;
  return render(scene, o);
}

TEST(SurfaceAovs, DepthNormalAlbedoIdAndPositionOfASphere) {
  const Scene s = test::load_scene_text(kSpheres);
  const RenderResult r = render_aovs(s, 0);
  const int w = 32;
  int on_sphere = 0, missed = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const double px = ((x + 0.5) / w * 2 - 1) * 2, py = (1 - (y + 0.5) / w * 2) * 2;
      const double r2 = px * px + py * py;
      if (r2 < 0.95) {
        ++on_sphere;
        const double z = std::sqrt(1 - r2);
        EXPECT_NEAR(r.surface.depth[i], 5 - z, 1e-4) << x << "," << y;
        EXPECT_NEAR(r.surface.normal[i].x, px, 1e-4);
        EXPECT_NEAR(r.surface.normal[i].z, z, 1e-4);
        EXPECT_NEAR(r.surface.position[i].x, 1000 + px, 1e-3);  // world, not rebased
        EXPECT_NEAR(r.surface.position[i].z, z, 1e-3);
        EXPECT_EQ(r.surface.albedo[i], Color(0.8f, 0.6f, 0.4f));
        EXPECT_EQ(r.surface.object[i], 0.f);
      } else if (!(r.surface.depth[i] < kInfinity)) {
        ++missed;
        EXPECT_EQ(r.surface.object[i], -1.f);
      } else if (r2 > 1.05) {
        EXPECT_EQ(r.surface.object[i], 1.f);  // the small sphere, the only other object
        EXPECT_EQ(r.surface.albedo[i], Color(0.1f, 0.2f, 0.3f));
      }
    }
  EXPECT_GT(on_sphere, 150);
  EXPECT_GT(missed, 300);
}

TEST(SurfaceAovs, TheSameBytesForAnyThreadCount) {
  const Scene s = test::load_scene_text(kSpheres);
  const RenderResult a = render_aovs(s, 1, 4), b = render_aovs(s, 2, 4);
  EXPECT_EQ(a.surface.depth, b.surface.depth);
  EXPECT_EQ(a.surface.object, b.surface.object);
  EXPECT_EQ(a.surface.normal, b.surface.normal);
  EXPECT_EQ(a.surface.albedo, b.surface.albedo);
  EXPECT_EQ(a.surface.position, b.surface.position);
}

TEST(SurfaceAovs, CommandLineWritesTheExrChannelsAndPreviews) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kSpheres);
  const std::string out = dir.file("o.exr");
  const test::AppRun run =
      test::run_whitted({"render", scene, "-o", out, "-q", "--aov",
                         "position,id,depth,normal,albedo", "--aov-png", "--threads", "1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ImageData img = read_image(out);
  const std::vector<std::string> want = {"R",   "G",   "B",        "Z",        "N.X",
                                         "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B",
                                         "id",  "P.X", "P.Y",      "P.Z"};
  // In the documented order whatever order they were asked in (OIIO may sort them).
  std::vector<std::string> got = img.channel_names, sorted_want = want;
  std::sort(got.begin(), got.end());
  std::sort(sorted_want.begin(), sorted_want.end());
  EXPECT_EQ(got, sorted_want);
  for (const char* p : {"depth", "normal", "albedo", "id", "position"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("o.") + p + ".png"))) << p;
  // The same bytes with two threads.
  const std::string out2 = dir.file("o2.exr");
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", out2, "-q", "--aov",
                               "position,id,depth,normal,albedo", "--threads", "2"})
                .exit_code,
            0);
  EXPECT_EQ(read_image(out2).pixels, img.pixels);
  EXPECT_EQ(test::run_whitted({"render", scene, "-o", out, "-q", "--aov", "velocity"}).exit_code,
            2);
  EXPECT_EQ(
      test::run_whitted({"render", scene, "-o", out, "-q", "--aov", "depth", "--aa", "adaptive"})
          .exit_code,
      2);
}

/// A 16 x 8 equirectangular image: the left half (u < 0.5: from +z round
/// through -x) red, the right half green; the upper half bright, the lower dim.
std::string write_environment(const test::TempDir& dir) {
  std::vector<float> px;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      const float k = y < 4 ? 1.f : 0.25f;
      px.push_back(x < 8 ? k : 0.f);
      px.push_back(x < 8 ? 0.f : k);
      px.push_back(0.f);
    }
  const std::string path = dir.file("env.exr");
  write_raw_image(path, 16, 8, 3, px, {"R", "G", "B"});
  return path;
}

TEST(Environment, EscapingRaysSeeTheImageDiffuseSurfacesDoNot) {
  test::TempDir dir;
  write_environment(dir);
  // Looking along +x and 45 degrees up: u = 0.5 + (pi/2) / (2 pi) = 0.75, v = 0.25,
  // the middle of the green half's bright rows.
  std::string text = R"({
    "camera": {"type": "perspective", "eye": [0, 0, 0], "look_at": [1, 1, 0], "up": [0, 1, 0], "fov_y_deg": 10},
    "image": {"width": 8, "height": 8},
    "render": {"environment": {"file": "env.exr", "intensity": 2}},
    "materials": {"white": {"diffuse": [1, 1, 1]}},
    "objects": [{"type": "sphere", "center": [0, -100, -50], "radius": 20, "material": "white"}]})";
  Scene s = load_scene(dir.write("e.json", text));
  ASSERT_GE(s.settings.environment.texture, 0);
  const RenderResult r = render(s, RenderOptions{});
  const Color c = r.film.at(4, 4);
  EXPECT_GT(c.g, 1.f);  // bright green, doubled by the intensity
  EXPECT_LT(c.r, 0.1f);
  // Rotated half a turn about +y, the same view sees the red half.
  s.settings.environment.rotation_deg = 180.f;
  const Color turned = render(s, RenderOptions{}).film.at(4, 4);
  EXPECT_GT(turned.r, 1.f);
  EXPECT_LT(turned.g, 0.1f);
  // A diffuse sphere without lights stays black: the environment lights nothing.
  text.replace(text.find("[1, 1, 0]"), 9, "[0, -100, -50]");
  const Scene facing = load_scene(dir.write("d.json", text));
  EXPECT_EQ(render(facing, RenderOptions{}).film.at(4, 4), Color(0.f));
  // A missing image is the scene's error at its pointer.
  text.replace(text.find("env.exr"), 7, "gone.exr");
  try {
    load_scene(dir.write("m.json", text));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/render/environment/file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace whitted
