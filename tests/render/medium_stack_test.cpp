#include "render/medium_stack.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

TEST(MediumStack, StartsInAirAndPopsBackToTheEnclosingMedium) {
  MediumStack air;
  EXPECT_FLOAT_EQ(air.current_ior(), 1.f);
  MediumStack in_glass = air.entered(7, 1.5f);
  MediumStack in_water = in_glass.entered(9, 1.33f);
  EXPECT_FLOAT_EQ(in_water.current_ior(), 1.33f);
  EXPECT_FLOAT_EQ(in_water.left(9).current_ior(), 1.5f);
  EXPECT_FLOAT_EQ(in_water.left(9).left(7).current_ior(), 1.f);
}

TEST(MediumStack, LeavingAnOuterObjectFirstKeepsTheInnerOne) {
  // Overlapping solids: leave the glass while still inside the water.
  MediumStack s = MediumStack{}.entered(7, 1.5f).entered(9, 1.33f).left(7);
  EXPECT_EQ(s.size(), 1);
  EXPECT_FLOAT_EQ(s.current_ior(), 1.33f);
  EXPECT_FLOAT_EQ(s.ior_of(7, 2.f), 2.f) << "not inside 7 any more";
}

TEST(MediumStack, LeavingAnObjectNeverEnteredChangesNothing) {
  MediumStack s = MediumStack{}.entered(3, 1.2f);
  EXPECT_EQ(s.left(4).size(), 1);
  EXPECT_FLOAT_EQ(s.left(4).current_ior(), 1.2f);
}

TEST(MediumStack, OverflowForgetsTheOutermost) {
  MediumStack s;
  for (uint32_t i = 0; i < MediumStack::kCapacity + 3; ++i) s = s.entered(i, 1.f + i);
  EXPECT_EQ(s.size(), MediumStack::kCapacity);
  EXPECT_FLOAT_EQ(s.current_ior(), 1.f + MediumStack::kCapacity + 2);
}

}  // namespace
}  // namespace whitted
