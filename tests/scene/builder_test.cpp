// SceneBuilder's defaults for files that bring no camera or lights.

#include "scene/builder.h"

#include "core/error.h"

#include <limits>

#include <gtest/gtest.h>

namespace whitted {
namespace {

/// A unit sphere at the origin and, when `half > 0`, a square ground of half
/// width `half` under it; the distance of the default camera from the sphere.
double eye_distance(double half, bool with_sphere = true) {
  SceneBuilder b("test");
  if (with_sphere) b.add_sphere(DVec3(0.0), 1.0, 0);
  if (half > 0) {
    const DVec3 quad[] = {
        {-half, -1, -half}, {-half, -1, half}, {half, -1, half}, {half, -1, -half}};
    const glm::uvec3 tris[] = {{0, 1, 2}, {0, 2, 3}};
    const uint32_t mat[] = {0};
    b.add_mesh(quad, tris, {}, mat);
  }
  const Scene s = b.finish();
  return glm::length(DVec3(s.camera.eye) + s.origin);
}

TEST(DefaultFraming, AGroundThatDwarfsTheModelIsLeftOut) {
  // r = half the box diagonal (sqrt 3), seen with a 45 degree field: r / sin(22.5 deg).
  const double alone = eye_distance(0);
  EXPECT_NEAR(alone, std::sqrt(3.0) / std::sin(22.5 * kPi / 180), 1e-4);
  EXPECT_NEAR(eye_distance(500), alone, 1e-4);
  // A floor no bigger than ten times the model is part of the picture.
  EXPECT_GT(eye_distance(5), 2 * alone);
  // Only flat objects: they are the model.
  EXPECT_GT(eye_distance(500, false), 1000.0);
}

}  // namespace
}  // namespace whitted

namespace whitted {
namespace {

TEST(SceneBuilderChecks, ExactDuplicateTrianglesAreLeftOutWithAWarning) {
  SceneBuilder b("dups");
  const DVec3 p[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  // The same triangle three times (once through other vertices, corners
  // rotated), its mirror image (another winding: kept) and a copy in another
  // material (kept).
  const glm::uvec3 t[] = {{0, 1, 2}, {0, 1, 2}, {5, 3, 4}, {0, 2, 1}, {0, 1, 2}};
  const uint32_t m[] = {0, 0, 0, 0, 1};
  b.add_material(default_material());
  b.add_mesh(p, t, {}, m);
  const Scene s = b.finish();
  ASSERT_EQ(s.geometry.tri_indices.size(), 3u);
  EXPECT_EQ(s.geometry.tri_material[2], 1u);
  ASSERT_EQ(s.warnings.messages.size(), 1u);
  EXPECT_NE(s.warnings.messages[0].find("2 duplicate triangle(s) left out"), std::string::npos);
}

TEST(SceneBuilderChecks, ObjectsAndLightsMustBeWithinFloatReach) {
  // Distances count from the camera (the floating origin): framed by the
  // default camera, a sphere at 1e30 is fine; seen from the origin, it is not.
  SceneBuilder framed("framed");
  framed.add_sphere(DVec3(1e30, 0, 0), 1.0, 0);
  EXPECT_NO_THROW(framed.finish());
  SceneBuilder far("far");
  far.add_sphere(DVec3(1e30, 0, 0), 1.0, 0);
  CameraSpec origin;
  origin.look_at = DVec3(1, 0, 0);
  far.set_camera(origin);
  EXPECT_THROW(far.finish(), InputError);
  SceneBuilder hot("hot");
  hot.add_sphere(DVec3(0.0), 1.0, 0);
  LightSpec l;
  l.light.radiance = Color(std::numeric_limits<float>::infinity());
  hot.add_light(l);
  EXPECT_THROW(hot.finish(), InputError);
  SceneBuilder tiny("tiny");
  tiny.add_sphere(DVec3(1e12, 0, 0), 1.0, 0);
  CameraSpec c;
  c.eye = DVec3(0, 0, 5);
  c.look_at = DVec3(1e12, 0, 0);
  tiny.set_camera(c);
  const Scene s = tiny.finish();
  ASSERT_EQ(s.warnings.messages.size(), 1u);
  EXPECT_NE(s.warnings.messages[0].find("float precision cannot hit"), std::string::npos);
}

TEST(SceneBuilderChecks, InstancesAndVerticesAreCountedAgainstTheirLimits) {
  Limits limits;
  limits.instances = 3;
  limits.vertices = 5;
  SceneBuilder b("limits", limits);
  b.count_instances(3, "a");
  EXPECT_THROW(b.count_instances(1, "a"), InputError);
  b.count_vertices(5, "v");
  EXPECT_THROW(b.count_vertices(1, "v"), InputError);
}

}  // namespace
}  // namespace whitted
