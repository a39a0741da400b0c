#include "render/optics.h"

#include <gtest/gtest.h>

#include <random>

namespace whitted {
namespace {

Vec3 incident(float cos_i) {
  float s = std::sqrt(std::max(0.f, 1.f - cos_i * cos_i));
  return {s, 0.f, cos_i};  // wo in the xz plane, normal +z
}

TEST(Optics, ReflectMirrorsAboutTheNormal) {
  Vec3 n{0, 0, 1};
  Vec3 r = reflect(glm::normalize(Vec3(1, 2, 3)), n);
  EXPECT_NEAR(r.x, -1 / std::sqrt(14.f), 1e-6f);
  EXPECT_NEAR(r.y, -2 / std::sqrt(14.f), 1e-6f);
  EXPECT_NEAR(r.z, 3 / std::sqrt(14.f), 1e-6f);
}

TEST(Optics, RefractionSatisfiesSnellsLawAndStaysUnit) {
  const Vec3 n{0, 0, 1};
  for (float eta : {1 / 2.42f, 1 / 1.5f, 1.f, 1.33f, 1.5f, 2.42f}) {
    for (int i = 0; i <= 2000; ++i) {
      float cos_i = i / 2000.f;
      Vec3 wo = incident(cos_i);
      std::optional<Vec3> t = refract(wo, n, eta);
      float sin_i = std::sqrt(std::max(0.f, 1.f - cos_i * cos_i));
      if (eta * sin_i < 0.999f) {
        ASSERT_TRUE(t.has_value()) << "eta " << eta << " cos " << cos_i;
        float sin_t = std::sqrt(t->x * t->x + t->y * t->y);
        EXPECT_NEAR(eta * sin_i, sin_t, 2e-6f) << "Snell residual";
        EXPECT_NEAR(glm::length(*t), 1.f, 4e-7f);
        EXPECT_LT(t->z, 0.f) << "transmitted to the other side";
      }
      if (eta * sin_i > 1.001f) {
        EXPECT_FALSE(t.has_value()) << "total internal reflection";
      }
    }
  }
}

TEST(Optics, IndexMatchedInterfacePassesStraightThrough) {
  Vec3 wo = glm::normalize(Vec3(0.3f, -0.2f, 0.9f));
  std::optional<Vec3> t = refract(wo, {0, 0, 1}, 1.f);
  ASSERT_TRUE(t);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR((*t)[k], -wo[k], 1.2e-7f);
  EXPECT_FLOAT_EQ(fresnel_dielectric(0.7f, 1.f), 0.f);
}

TEST(Optics, TotalInternalReflectionStartsExactlyPastTheCriticalAngle) {
  const float eta = 1.5f;  // glass to air
  const double critical_sin = 1.0 / eta;
  const float cos_c = static_cast<float>(std::sqrt(1.0 - critical_sin * critical_sin));
  // Slightly steeper than critical: refracts. Slightly shallower: reflects totally.
  float steeper = std::nextafter(cos_c, 1.f), shallower = cos_c;
  for (int k = 0; k < 4; ++k) steeper = std::nextafter(steeper, 1.f);
  for (int k = 0; k < 4; ++k) shallower = std::nextafter(shallower, 0.f);
  EXPECT_TRUE(refract(incident(steeper), {0, 0, 1}, eta).has_value());
  EXPECT_LT(fresnel_dielectric(steeper, eta), 1.f);
  EXPECT_FALSE(refract(incident(shallower), {0, 0, 1}, eta).has_value());
  EXPECT_EQ(fresnel_dielectric(shallower, eta), 1.f);
  EXPECT_EQ(fresnel_dielectric(0.f, eta), 1.f) << "grazing from inside";
}

TEST(Optics, FresnelMatchesKnownValuesAndNeverLeavesTheUnitInterval) {
  // Normal incidence air to glass: ((1 - 1.5) / (1 + 1.5))^2 = 0.04.
  EXPECT_NEAR(fresnel_dielectric(1.f, 1 / 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(1.f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(0.f, 1 / 1.5f), 1.f, 1e-6f) << "grazing incidence reflects all";
  // Brewster's angle: the p-polarised part vanishes, R = rs^2 / 2.
  const double brewster = std::atan(1.5);
  const float cb = static_cast<float>(std::cos(brewster));
  const double ct = std::cos(std::asin(std::sin(brewster) / 1.5));
  const double rs = (std::cos(brewster) - 1.5 * ct) / (std::cos(brewster) + 1.5 * ct);
  EXPECT_NEAR(fresnel_dielectric(cb, 1 / 1.5f), 0.5 * rs * rs, 1e-6);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f), e(0.3f, 3.f);
  for (int i = 0; i < 100000; ++i) {
    float F = fresnel_dielectric(u(rng), e(rng));
    ASSERT_TRUE(F >= 0.f && F <= 1.f) << F;
    float R = F, T = 1.f - F;
    ASSERT_NEAR(R + T, 1.f, 1e-6f);
  }
}

TEST(Optics, NoNaNAtTheEdgesOfTheDomain) {
  const Vec3 n{0, 0, 1};
  for (float c : {-0.f, 0.f, 1.f, std::nextafter(1.f, 2.f), -1.f, std::nextafter(-1.f, -2.f)}) {
    for (float eta : {1 / 2.42f, 1.f, 2.42f}) {
      float F = fresnel_dielectric(c, eta);
      EXPECT_FALSE(std::isnan(F));
      Vec3 wo{std::sqrt(std::max(0.f, 1.f - c * c)), 0.f, c};
      if (auto t = refract(wo, n, eta)) {
        EXPECT_TRUE(is_finite(*t));
      }
    }
  }
}

}  // namespace
}  // namespace whitted
