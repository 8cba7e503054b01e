#include "core/rm/rm_options.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

namespace rimu {
namespace {

TEST(RmOptions, DefaultsAreValid) {
  EXPECT_TRUE(RmOptions{}.validate().has_value());
  RmOptions o;
  o.latitude_deg = 50.45;
  EXPECT_TRUE(o.validate().has_value());
  EXPECT_GE(o.buffer_capacity(), 10000u);
}

struct Bad {
  const char* key;
  std::function<void(RmOptions&)> set;
};

// What validate() keeps: the rules across fields and the tuning constants without a config
// key. A key's own range is the config schema's (tests/config/config_pointer_test.cpp).
TEST(RmOptions, EveryBadValueIsRejectedNamingItsKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"axial_bias_min_s", [](RmOptions& o) { o.axial_bias_min_s = 80.0; }},  // above the window
      {"axial_bias_min_s", [](RmOptions& o) { o.axial_bias_window_s = 0.5; }},
      {"axial_bias_min_s", [=](RmOptions& o) { o.axial_bias_min_s = nan; }},
      {"vertical_tolerance_deg", [](RmOptions& o) { o.vertical_tolerance_deg = 60.0; }},
      {"magnets", [](RmOptions& o) { o.magnets = 6; }},  // not a multiple of 4 points
      {"magnets", [](RmOptions& o) { o.points = 0; }},   // no division by zero
      {"magnets", [](RmOptions& o) { o.points = 3; }},
      {"min_width_ratio", [](RmOptions& o) { o.min_width_ratio = 1.0; }},
      {"motion_threshold_rad_s", [](RmOptions& o) { o.motion_threshold_rad_s = 0.0; }},
      {"stop_s", [](RmOptions& o) { o.stop_s = -1.0; }},
      {"gap_factor", [](RmOptions& o) { o.gap_factor = 1.0; }},
      {"gap_factor", [=](RmOptions& o) { o.gap_factor = nan; }},
      {"vibration_sigmas", [](RmOptions& o) { o.vibration_sigmas = 0.5; }},
      {"still_rate_rad_s", [](RmOptions& o) { o.still_rate_rad_s = 2.0; }},
      {"still_force_m_s2", [](RmOptions& o) { o.still_force_m_s2 = 0.0; }},
      {"rough_ratio", [](RmOptions& o) { o.rough_ratio = 1.0; }},
      {"axial_zupt_max_rad_s", [](RmOptions& o) { o.axial_zupt_max_rad_s = 2.0; }},
      {"axial_acc_max_change", [](RmOptions& o) { o.axial_acc_max_change = -1.0; }},
      {"axial_acc_max_drift", [](RmOptions& o) { o.axial_acc_max_drift = 11.0; }},
      {"max_rev_period_s", [](RmOptions& o) { o.max_sample_rate_hz = 10000; o.max_rev_period_s = 100; }},
  };
  for (const Bad& b : bad) {
    RmOptions o;
    b.set(o);
    const auto ok = o.validate();
    ASSERT_FALSE(ok.has_value()) << b.key;
    EXPECT_EQ(ok.error().pointer, "/" + std::string(b.key)) << ok.error().text();
    EXPECT_EQ(ok.error().text().rfind("/" + std::string(b.key) + ": ", 0), 0u) << ok.error().text();
  }
  RmOptions six;
  six.magnets = 6;
  six.points = 2;
  EXPECT_TRUE(six.validate().has_value());
  RmOptions three;
  three.points = 3;
  EXPECT_EQ(three.validate().error().text(),
            "/magnets: 4 magnets cannot be split into 3 control points: must be a multiple of points");
  EXPECT_EQ(three.validate().error().member, &three.magnets);
}

}  // namespace
}  // namespace rimu
