// Limits (--limit NAME=N): each one rejects what is beyond it with an error
// naming the limit, and moves when set; the ceilings keep the program safe.

#include "scene/limits.h"
#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

const std::string kCamera =
    R"("camera": {"type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0]})";

std::string error_of(const std::string& path, const Limits& limits) {
  LoadOptions o;
  o.limits = limits;
  try {
    load_scene(path, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, ParseNamesAndRanges) {
  Limits l;
  l.set("film-mb=10");
  EXPECT_EQ(l.film_mb, 10);
  l.set("include-depth=3");
  EXPECT_EQ(l.include_depth, 3);
  EXPECT_THROW(l.set("film-mb"), InputError);
  EXPECT_THROW(l.set("film-mb=0"), InputError);
  EXPECT_THROW(l.set("film-mb=12x"), InputError);
  EXPECT_THROW(l.set("depth=513"), InputError);  // past the ceiling
  try {
    l.set("bogus=1");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("known: image-size, film-mb"), std::string::npos);
  }
  EXPECT_NE(Limits::describe().find("film-mb (film and per-pixel buffers, in MiB, default 4096"),
            std::string::npos);
}

TEST(Limits, FilmMemoryIsCheckedBeforeAllocating) {
  Limits l;
  EXPECT_EQ(l.check_film(1920, 1080, true, true), "");
  EXPECT_NE(l.check_film(60000, 60000, false, false).find("more than the limit film-mb=4096"),
            std::string::npos);
  l.film_mb = 1;
  EXPECT_NE(l.check_film(512, 512, false, false).find("film-mb=1"), std::string::npos);
  EXPECT_EQ(l.check_film(64, 64, false, false), "");
  // Adaptive sampling and cost AOVs take more memory per pixel.
  EXPECT_GT(Limits::film_bytes(100, 100, true, true), Limits::film_bytes(100, 100, false, false));

  test::TempDir dir;
  const std::string big =
      dir.write("big.json", "{" + kCamera + R"(, "image": {"width": 4000, "height": 4000}})");
  EXPECT_NE(error_of(big, l).find("big.json: /image: a 4000 x 4000 film needs"), std::string::npos);
  l.film_mb = 4096;
  EXPECT_EQ(error_of(big, l), "");
}

TEST(Limits, ImageSizeSppAndDepthInTheSceneFile) {
  test::TempDir dir;
  Limits l;
  l.image_size = 100;
  l.spp = 8;
  l.depth = 10;
  const std::string wide =
      dir.write("w.json", "{" + kCamera + R"(, "image": {"width": 101, "height": 10}})");
  EXPECT_NE(error_of(wide, l).find("/image/width"), std::string::npos);
  const std::string spp = dir.write("s.json", "{" + kCamera + R"(, "render": {"spp": 9}})");
  EXPECT_NE(error_of(spp, l).find("/render/spp"), std::string::npos);
  const std::string deep = dir.write("d.json", "{" + kCamera + R"(, "render": {"max_depth": 11}})");
  EXPECT_NE(error_of(deep, l).find("/render/max_depth"), std::string::npos);
  l.depth = 11;
  EXPECT_EQ(error_of(deep, l), "");
}

TEST(Limits, IncludeDepth) {
  test::TempDir dir;
  // a0 includes a1 includes ... a5 (a mesh-free leaf).
  for (int i = 0; i < 5; ++i) {
    std::string name = "a", next = "a";
    name += std::to_string(i);
    next += std::to_string(i + 1);
    dir.write(name + ".json",
              R"({"objects": [{"type": "include", "file": ")" + next + R"(.json"}]})");
  }
  dir.write("a5.json", R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1}]})");
  const std::string top = dir.write(
      "top.json", "{" + kCamera + R"(, "objects": [{"type": "include", "file": "a0.json"}]})");
  Limits l;
  EXPECT_EQ(error_of(top, l), "");
  l.include_depth = 4;
  const std::string e = error_of(top, l);
  EXPECT_NE(e.find("includes nested deeper than 4"), std::string::npos) << e;
  EXPECT_NE(e.find("--limit include-depth=N"), std::string::npos) << e;
}

TEST(Limits, Primitives) {
  test::TempDir dir;
  const std::string three = dir.write("p.json", "{" + kCamera + R"(, "objects": [
        {"type": "sphere", "center": [0,0,0], "radius": 1},
        {"type": "triangle", "vertices": [[0,0,0], [1,0,0], [0,1,0]]},
        {"type": "plane", "point": [0,0,0], "normal": [0,1,0]}]})");
  Limits l;
  l.primitives = 3;
  EXPECT_EQ(error_of(three, l), "");
  l.primitives = 2;
  EXPECT_NE(error_of(three, l).find("more than 2 primitives"), std::string::npos);
}

TEST(Limits, TheDeepestRecursionAllowedRendersOnWorkerThreads) {
  // Two facing mirrors: every camera ray bounces to the depth limit's ceiling,
  // on TBB workers (4 MB stacks) as well as the main thread.
  Scene s = test::load_scene_text("{" + kCamera + R"(,
      "image": {"width": 64, "height": 64},
      "materials": {"m": {"diffuse": [0, 0, 0], "reflective": 1}},
      "lights": [{"type": "point", "position": [0, 0.5, 4]}],
      "objects": [{"type": "plane", "point": [0,0,-1], "normal": [0,0,1], "material": "m"},
                  {"type": "plane", "point": [0,0,6], "normal": [0,0,-1], "material": "m"}]})");
  s.settings.max_depth = 512;
  RenderOptions o;
  o.threads = 2;
  const RenderResult r = render(s, o);
  EXPECT_GT(r.counters.of(RayKind::kReflection), 64u * 64u * 500u);
}

TEST(SpecialFiles, DevicesAndPipesAreNeverRead) {
  // Each of these was read forever (an OBJ's mtllib through tinyobjloader) or
  // could be: only regular files are opened.
  test::TempDir dir;
  EXPECT_NE(error_of("/dev/zero", Limits{}).find("/dev/zero: not a regular file"),
            std::string::npos);
  const std::string include = dir.write(
      "inc.json", "{" + kCamera + R"(, "objects": [{"type": "include", "file": "/dev/zero"}]})");
  EXPECT_NE(error_of(include, Limits{})
                .find("/objects/0/file: cannot open '/dev/zero' (not a regular file"),
            std::string::npos);
  const std::string obj =
      dir.write("m.obj", "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Scene s = load_scene(obj);
  ASSERT_FALSE(s.warnings.messages.empty());
  EXPECT_NE(s.warnings.messages[0].find("not found or not a regular file"), std::string::npos)
      << s.warnings.messages[0];
  EXPECT_EQ(s.geometry.triangle_count(), 1u);
}

}  // namespace
}  // namespace whitted
