#include "scene/polygon.h"

#include <gtest/gtest.h>

#include <cmath>

namespace whitted {
namespace {

double area(const std::vector<DVec3>& p, const std::vector<glm::uvec3>& tris, DVec3 normal) {
  double a = 0;
  for (const glm::uvec3& t : tris)
    a += 0.5 * glm::dot(glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]), normal);
  return a;
}

TEST(Polygon, ConvexPolygonsComeOutAsTheFanFromTheFirstCorner) {
  const std::vector<DVec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<glm::uvec3> tris;
  triangulate_polygon(quad, tris);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_EQ(tris[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(tris[1], glm::uvec3(0, 2, 3));
}

TEST(Polygon, ConcavePolygonsAreCoveredExactlyWithTheirWinding) {
  // An L: a 2 x 2 square without one unit square, area 3, in the xz plane, so the
  // projection drops y and must keep the winding.
  const std::vector<DVec3> l = {{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}};
  std::vector<glm::uvec3> tris;
  triangulate_polygon(l, tris);
  ASSERT_EQ(tris.size(), 4u);
  const DVec3 n(0, 1, 0);
  EXPECT_NEAR(area(l, tris, n), 3.0, 1e-12);  // every triangle wound as the polygon, none outside
  for (const glm::uvec3& t : tris)
    EXPECT_GT(glm::dot(glm::cross(l[t.y] - l[t.x], l[t.z] - l[t.x]), n), 0.0);
  // Written from corner 4, a fan would wind a triangle backwards over the notch
  // (its signed areas would still sum to 3): every triangle must face the same way.
  std::vector<DVec3> rotated(l.begin() + 4, l.end());
  rotated.insert(rotated.end(), l.begin(), l.begin() + 4);
  tris.clear();
  triangulate_polygon(rotated, tris);
  EXPECT_NEAR(area(rotated, tris, n), 3.0, 1e-12);
  for (const glm::uvec3& t : tris)
    EXPECT_GT(glm::dot(glm::cross(rotated[t.y] - rotated[t.x], rotated[t.z] - rotated[t.x]), n),
              0.0);
}

TEST(Polygon, DegenerateAndHugePolygonsStillGiveTriangles) {
  const std::vector<DVec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  std::vector<glm::uvec3> tris;
  triangulate_polygon(line, tris);
  EXPECT_EQ(tris.size(), 2u);  // fanned: zero area, never a hang
  std::vector<DVec3> circle;
  for (size_t i = 0; i < kMaxEarClipCorners + 1; ++i) {
    const double a = 2 * kPi * double(i) / double(kMaxEarClipCorners + 1);
    circle.push_back({std::cos(a), std::sin(a), 0});
  }
  tris.clear();
  triangulate_polygon(circle, tris);
  EXPECT_EQ(tris.size(), circle.size() - 2);
}

}  // namespace
}  // namespace whitted
