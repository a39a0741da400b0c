#pragma once
// Perspective and orthographic cameras (DESIGN.md 4.2).

#include "core/math.h"
#include "core/ray.h"

namespace whitted {

enum class CameraType : uint8_t { kPerspective, kOrthographic };

struct Camera {
  CameraType type = CameraType::kPerspective;
  Vec3 eye{0.f};  ///< rebased: the floating origin is the eye, so this is usually 0
  Vec3 forward{0.f, 0.f, -1.f};
  Vec3 right{1.f, 0.f, 0.f};
  Vec3 up{0.f, 1.f, 0.f};
  float fov_y_deg = 40.f;
  float ortho_height = 2.f;

  /// The ray through film position (fx, fy) in [0,1]^2, fy downward from the top.
  Ray generate(float fx, float fy, float aspect) const {
    float sx = 2.f * fx - 1.f, sy = 1.f - 2.f * fy;
    Ray r;
    if (type == CameraType::kPerspective) {
      float th = std::tan(static_cast<float>(fov_y_deg * kPi / 360.0));
      r.org = eye;
      r.dir = glm::normalize(forward + (sx * th * aspect) * right + (sy * th) * up);
    } else {
      float h = 0.5f * ortho_height;
      r.org = eye + (sx * h * aspect) * right + (sy * h) * up;
      r.dir = forward;
    }
    return r;
  }
};

}  // namespace whitted
