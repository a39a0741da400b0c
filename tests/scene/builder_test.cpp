// SceneBuilder's defaults for files that bring no camera or lights.

#include "scene/builder.h"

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
