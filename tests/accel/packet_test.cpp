// Rays traced together (SceneIntersector::intersect_packet) get exactly the
// answers they get one by one: hit, primitive, t and barycentrics, for full
// and partial packets, with untraceable rays among them, on every structure.

#include "accel/accelerator.h"
#include "lab/cross_check.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstring>

namespace whitted {
namespace {

class Packets : public testing::TestWithParam<std::string> {};

TEST_P(Packets, AnswerAsSingleRaysDo) {
  for (const char* file : {"showcase.json", "cornell.json", "whitted1980.json"}) {
    Scene scene = load_scene(test::source_path(std::string("scenes/") + file));
    const SceneIntersector is(scene.geometry, build_accelerator(GetParam(), scene.geometry));
    CheckOptions opt;
    opt.rays = 20000;
    std::vector<RaySet> sets = check_ray_sets(scene, is, opt);
    uint64_t hits = 0, rays = 0;
    for (const RaySet& set : sets) {
      if (set.any_hit) continue;
      std::vector<Ray> all = set.rays;
      // Untraceable rays ride along (a NaN origin, a zero direction), and one
      // from beyond the coordinate limit, which Embree cannot take (it aborts).
      if (all.size() > 30) {
        all[5].org.x = NAN;
        all[13].dir = Vec3(0.f);
        all[21].org.y = 1e30f;
      }
      for (size_t first = 0; first < all.size();) {
        // Full packets, and partial ones of 1 to kMaxPacket - 1 rays.
        const size_t count =
            std::min<size_t>(all.size() - first, first % 3 ? kMaxPacket : 1 + first % 7);
        Hit together[kMaxPacket];
        for (size_t i = 0; i < count; ++i) together[i] = Hit{all[first + i].tmax};
        const unsigned found =
            is.intersect_packet(std::span(all).subspan(first, count), std::span(together, count));
        for (size_t i = 0; i < count; ++i) {
          Hit alone{all[first + i].tmax};
          const bool hit = is.intersect(all[first + i], alone);
          ASSERT_EQ(hit, (found >> i & 1u) != 0) << file << " " << set.name << " " << first + i;
          EXPECT_EQ(0, std::memcmp(&alone, &together[i], sizeof(Hit)))
              << file << " " << set.name << " ray " << first + i;
          hits += hit;
          ++rays;
        }
        EXPECT_EQ(found >> count, 0u);
        first += count;
      }
    }
    EXPECT_GT(rays, 10000u);
    EXPECT_GT(hits, rays / 4) << file;
  }
}

INSTANTIATE_TEST_SUITE_P(Structures, Packets, testing::ValuesIn(accelerator_names()));

}  // namespace
}  // namespace whitted
