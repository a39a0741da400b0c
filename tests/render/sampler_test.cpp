#include "render/sampler.h"

#include <gtest/gtest.h>

#include <set>

namespace whitted {
namespace {

TEST(PixelSampler, OneSampleIsThePixelCentre) {
  PixelSampler s(1, 42);
  EXPECT_EQ(s.sample(123, 0), Vec2(0.5f, 0.5f));
}

TEST(PixelSampler, SquareCountsAreStratifiedOnAGrid) {
  PixelSampler s(16, 3);
  std::set<std::pair<int, int>> cells;
  for (int i = 0; i < 16; ++i) {
    Vec2 p = s.sample(77, i);
    ASSERT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
    cells.insert({int(p.x * 4), int(p.y * 4)});
  }
  EXPECT_EQ(cells.size(), 16u);
}

TEST(PixelSampler, OtherCountsAreNRooks) {
  for (int n : {2, 3, 5, 6, 10}) {
    PixelSampler s(n, 5);
    std::set<int> rows, cols;
    for (int i = 0; i < n; ++i) {
      Vec2 p = s.sample(1000, i);
      cols.insert(int(p.x * n));
      rows.insert(int(p.y * n));
    }
    EXPECT_EQ(int(cols.size()), n);
    EXPECT_EQ(int(rows.size()), n);
  }
}

TEST(PixelSampler, IsAPureFunctionOfSeedPixelAndSample) {
  PixelSampler a(4, 9), b(4, 9), c(4, 10);
  EXPECT_EQ(a.sample(5, 2), b.sample(5, 2));
  EXPECT_NE(a.sample(5, 2), c.sample(5, 2));
  EXPECT_NE(a.sample(5, 2), a.sample(6, 2));
}

}  // namespace
}  // namespace whitted
