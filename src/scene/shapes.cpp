#include "scene/shapes.h"

namespace whitted {

namespace {

using Coefficients = std::array<double, 10>;

/// A flat disc cap at local height y of radius r; `up` chooses the outward side.
void add_cap(SceneBuilder& b, const DMat4& l2w, double y, double r, bool up, uint32_t material,
             uint32_t object) {
  Coefficients c{};
  c[7] = up ? 1.0 : -1.0;  // H y + J = 0 with the gradient pointing outwards
  c[9] = up ? -y : y;
  b.add_quadric(c, l2w, DVec3(-r, y, -r), DVec3(r, y, r), r * r, material, object);
}

}  // namespace

DMat4 axis_frame(DVec3 base, DVec3 axis) {
  DVec3 y = glm::normalize(axis);
  DVec3 helper = std::fabs(y.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 0, 1);
  DVec3 x = glm::normalize(glm::cross(helper, y));
  DVec3 z = glm::cross(x, y);
  DMat4 m(1.0);
  m[0] = glm::dvec4(x, 0.0);
  m[1] = glm::dvec4(y, 0.0);
  m[2] = glm::dvec4(z, 0.0);
  m[3] = glm::dvec4(base, 1.0);
  return m;
}

void add_cone(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double r0, double r1,
              bool capped, uint32_t material) {
  const double h = glm::length(axis);
  const DMat4 l2w = xf * axis_frame(base, axis);
  const uint32_t object = b.new_object();
  // x^2 + z^2 = (r0 + s y)^2 with s the radius slope.
  const double s = (r1 - r0) / h;
  Coefficients c{};
  c[0] = 1.0;
  c[1] = -s * s;
  c[2] = 1.0;
  c[7] = -2.0 * r0 * s;
  c[9] = -r0 * r0;
  const double rmax = std::max(r0, r1);
  b.add_quadric(c, l2w, DVec3(-rmax, 0.0, -rmax), DVec3(rmax, h, rmax), -1.0, material, object);
  if (capped) {
    if (r0 > 0) add_cap(b, l2w, 0.0, r0, false, material, object);
    if (r1 > 0) add_cap(b, l2w, h, r1, true, material, object);
  }
}

void add_paraboloid(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double radius,
                    bool capped, uint32_t material) {
  const double h = glm::length(axis);
  const DMat4 l2w = xf * axis_frame(base, axis);
  const uint32_t object = b.new_object();
  Coefficients c{};
  c[0] = 1.0;
  c[2] = 1.0;
  c[7] = -radius * radius / h;
  b.add_quadric(c, l2w, DVec3(-radius, 0.0, -radius), DVec3(radius, h, radius), -1.0, material,
                object);
  if (capped) add_cap(b, l2w, h, radius, true, material, object);
}

void add_hyperboloid(SceneBuilder& b, const DMat4& xf, DVec3 base, DVec3 axis, double waist_radius,
                     double end_radius, bool capped, uint32_t material) {
  const double h = glm::length(axis);
  const DMat4 l2w = xf * axis_frame(base, axis);
  const uint32_t object = b.new_object();
  // x^2 + z^2 - k (y - h/2)^2 - w^2 = 0 with k chosen so the ends have end_radius.
  const double half = 0.5 * h;
  const double k = (end_radius * end_radius - waist_radius * waist_radius) / (half * half);
  Coefficients c{};
  c[0] = 1.0;
  c[1] = -k;
  c[2] = 1.0;
  c[7] = k * h;
  c[9] = -k * half * half - waist_radius * waist_radius;
  b.add_quadric(c, l2w, DVec3(-end_radius, 0.0, -end_radius), DVec3(end_radius, h, end_radius),
                -1.0, material, object);
  if (capped) {
    add_cap(b, l2w, 0.0, end_radius, false, material, object);
    add_cap(b, l2w, h, end_radius, true, material, object);
  }
}

void add_ellipsoid(SceneBuilder& b, const DMat4& xf, DVec3 centre, DVec3 radii, uint32_t material) {
  DMat4 l2w = xf;
  l2w[3] = xf * glm::dvec4(centre, 1.0);
  Coefficients c{};
  c[0] = 1.0 / (radii.x * radii.x);
  c[1] = 1.0 / (radii.y * radii.y);
  c[2] = 1.0 / (radii.z * radii.z);
  c[9] = -1.0;
  b.add_quadric(c, l2w, -radii, radii, -1.0, material, b.new_object());
}

bool is_similarity(const DMat4& m, double& scale) {
  DMat3 l(m);
  DMat3 g = glm::transpose(l) * l;
  double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
  if (!(s2 > 0)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(g[i][j] - (i == j ? s2 : 0.0)) > 1e-12 * s2) return false;
  scale = std::sqrt(s2);
  return true;
}

}  // namespace whitted
