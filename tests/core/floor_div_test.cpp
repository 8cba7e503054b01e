#include "core/floor_div.hpp"

#include <gtest/gtest.h>

namespace rimu {
namespace {

TEST(FloorDiv, RoundsTowardMinusInfinity) {
  EXPECT_EQ(floor_div(7, 4), 1);
  EXPECT_EQ(floor_div(8, 4), 2);
  EXPECT_EQ(floor_div(0, 4), 0);
  EXPECT_EQ(floor_div(-1, 4), -1);  // truncation would give 0
  EXPECT_EQ(floor_div(-4, 4), -1);
  EXPECT_EQ(floor_div(-5, 4), -2);
  EXPECT_EQ(floor_div(5, -4), -2);
  EXPECT_EQ(floor_div(-5, -4), 1);
}

}  // namespace
}  // namespace rimu
