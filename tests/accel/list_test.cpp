#include "accel/accelerator.h"

#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

TEST(Accelerator, NamesListIncludesList) {
  auto names = accelerator_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "list"), names.end());
  EXPECT_THROW(build_accelerator("nope", Geometry{}), InputError);
}

TEST(ListAccel, ClosestHitAndAnyHitOverMixedPrimitives) {
  Scene s = test::load_scene_text(R"({
    "camera": {"type": "perspective", "eye": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [
      {"type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"type": "sphere", "center": [0, 0, -3], "radius": 1},
      {"type": "triangle", "vertices": [[-1,-1,2],[1,-1,2],[0,1,2]]},
      {"type": "plane", "point": [0, 0, -10], "normal": [0, 0, 1]}]})");
  SceneIntersector is(s.geometry, build_accelerator("list", s.geometry));
  Ray r{{0, 0, 0}, {0, 0, -1}};  // the eye is the origin
  Hit h{r.tmax};
  ASSERT_TRUE(is.intersect(r, h));
  EXPECT_EQ(s.geometry.kind(h.prim), PrimKind::kTriangle);
  EXPECT_NEAR(h.t, 8.f, 1e-5f);
  Ray past{{0, 0, 0}, {0, 0, -1}, 8.5f, kInfinity};
  Hit h2{past.tmax};
  ASSERT_TRUE(is.intersect(past, h2));
  EXPECT_NEAR(h2.t, 9.f, 1e-5f) << "front of the first sphere";
  EXPECT_TRUE(is.occluded({{0, 0, 0}, {0, 0, -1}, 0.f, 30.f}));
  EXPECT_FALSE(is.occluded({{0, 0, 0}, {0, 0, -1}, 0.f, 7.f}));
  EXPECT_TRUE(is.occluded({{0, 3, -15}, {0, 0, -1}, 0.f, 10.f})) << "the unbounded plane occludes";
  Hit miss{kInfinity};
  EXPECT_FALSE(is.intersect({{0, 0, 0}, {0, 0, 1}}, miss));
}

TEST(ListAccel, TiesGoToTheLowerPrimitiveId) {
  Scene s = test::load_scene_text(R"({
    "camera": {"type": "perspective", "eye": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [
      {"type": "triangle", "vertices": [[-1,-1,0],[1,-1,0],[0,1,0]]},
      {"type": "triangle", "vertices": [[-1,-1,0],[1,-1,0],[0,1,0]]}]})");
  SceneIntersector is(s.geometry, build_accelerator("list", s.geometry));
  Hit h{kInfinity};
  ASSERT_TRUE(is.intersect({{0, 0, 0}, {0, 0, -1}}, h));
  EXPECT_EQ(h.prim, 0u);
}

}  // namespace
}  // namespace whitted
