#include "core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rimu {
namespace {

TEST(Units, AnglesAndRates) {
  EXPECT_DOUBLE_EQ(180.0 * deg_to_rad, std::numbers::pi);
  EXPECT_DOUBLE_EQ(std::numbers::pi * rad_to_deg, 180.0);
  EXPECT_DOUBLE_EQ(two_pi * rad_to_deg, 360.0);
  EXPECT_DOUBLE_EQ(rad_from_deg(90.0), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(deg_from_rad(std::numbers::pi / 4), 45.0);
  // 15 °/s is 54 000 °/h; the Earth turns 360° in a sidereal day (86 164.1 s).
  EXPECT_DOUBLE_EQ(15.0 * deg_to_rad * rad_s_to_deg_h, 54000.0);
  EXPECT_NEAR(earth_rate * 86164.1, two_pi, 1e-6);
}

TEST(Units, FileConversionsKeepTheirRounding) {
  // What the config files were always converted with: x·π/180, not x·(π/180). For 3° the
  // two differ in the last bit, and the round trip of 3° through the file form is exact.
  EXPECT_EQ(rad_from_deg(3.0), 3.0 * std::numbers::pi / 180.0);
  EXPECT_NE(rad_from_deg(3.0), 3.0 * deg_to_rad);
  EXPECT_EQ(deg_from_rad(rad_from_deg(3.0)), 3.0);
}

TEST(Units, Gravity) {
  EXPECT_DOUBLE_EQ(standard_gravity * m_s2_to_mg, 1000.0);
  EXPECT_DOUBLE_EQ(micro_g * 1e6, standard_gravity);
  EXPECT_EQ(micro_g, 9.80665e-6);
}

}  // namespace
}  // namespace rimu
