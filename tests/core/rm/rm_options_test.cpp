#include "core/rm/rm_options.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

namespace rimu {
namespace {

TEST(RmOptions, DefaultsAreValid) {
  EXPECT_FALSE(RmOptions{}.validate().has_value());
  RmOptions o;
  o.latitude_deg = 50.45;
  EXPECT_FALSE(o.validate().has_value());
  EXPECT_GE(o.buffer_capacity(), 10000u);
}

struct Bad {
  const char* key;
  std::function<void(RmOptions&)> set;
};

TEST(RmOptions, EveryBadValueIsRejectedNamingItsKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"mode", [](RmOptions& o) { o.mode = static_cast<RmMode>(7); }},
      {"points", [](RmOptions& o) { o.points = 3; }},
      {"points", [](RmOptions& o) { o.points = 0; }},
      {"bias", [](RmOptions& o) { o.bias = static_cast<BiasMethod>(9); }},
      {"passthrough_period_s", [](RmOptions& o) { o.passthrough_period_s = 0.0; }},
      {"passthrough_period_s", [=](RmOptions& o) { o.passthrough_period_s = nan; }},
      {"axial_bias_window_s", [](RmOptions& o) { o.axial_bias_window_s = -1.0; }},
      {"axial_bias_min_s", [](RmOptions& o) { o.axial_bias_min_s = 80.0; }},
      {"axial_bias_margin_s", [](RmOptions& o) { o.axial_bias_margin_s = -0.1; }},
      {"axial_bias_margin_s", [](RmOptions& o) { o.axial_bias_margin_s = 6.0; }},
      {"axial_bias_margin_s", [=](RmOptions& o) { o.axial_bias_margin_s = nan; }},
      {"axial_scale_revs", [](RmOptions& o) { o.axial_scale_revs = 0; }},
      {"coupling", [](RmOptions& o) { o.coupling = static_cast<CouplingMethod>(5); }},
      {"coupling_revs", [](RmOptions& o) { o.coupling_revs = 0; }},
      {"vertical_tolerance_deg", [](RmOptions& o) { o.vertical_tolerance_deg = 60.0; }},
      {"magnets", [](RmOptions& o) { o.magnets = 1; }},
      {"magnets", [](RmOptions& o) { o.magnets = 17; }},
      {"magnets", [](RmOptions& o) { o.magnets = 6; }},  // not a multiple of 4 points
      {"index", [](RmOptions& o) { o.index = static_cast<IndexAcquisition>(3); }},
      {"debounce_s", [](RmOptions& o) { o.debounce_s = -0.001; }},
      {"debounce_s", [](RmOptions& o) { o.debounce_s = 0.5; }},
      {"stall_factor", [](RmOptions& o) { o.stall_factor = 1.0; }},
      {"index_tolerance", [](RmOptions& o) { o.index_tolerance = 0.5; }},
      {"wide_ratio", [](RmOptions& o) { o.wide_ratio = 1.0; }},
      {"min_width_ratio", [](RmOptions& o) { o.min_width_ratio = 1.0; }},
      {"motion_threshold_rad_s", [](RmOptions& o) { o.motion_threshold_rad_s = 0.0; }},
      {"stop_s", [](RmOptions& o) { o.stop_s = -1.0; }},
      {"gap_factor", [](RmOptions& o) { o.gap_factor = 1.0; }},
      {"max_sample_rate_hz", [](RmOptions& o) { o.max_sample_rate_hz = 0.0; }},
      {"max_rev_period_s", [](RmOptions& o) { o.max_rev_period_s = 0.0; }},
      {"max_rev_period_s", [](RmOptions& o) { o.max_sample_rate_hz = 10000; o.max_rev_period_s = 100; }},
      {"latitude_deg", [](RmOptions& o) { o.latitude_deg = 91.0; }},
      {"axis_azimuth_deg", [](RmOptions& o) { o.axis_azimuth_deg = 361.0; }},
      {"axis_azimuth_deg", [=](RmOptions& o) { o.axis_azimuth_deg = nan; }},
      {"latitude_deg", [=](RmOptions& o) { o.latitude_deg = nan; }},
  };
  for (const Bad& b : bad) {
    RmOptions o;
    b.set(o);
    const auto err = o.validate();
    ASSERT_TRUE(err.has_value()) << b.key;
    EXPECT_EQ(err->field, b.key) << err->text();
    EXPECT_EQ(err->text().rfind(std::string(b.key) + ": ", 0), 0u) << err->text();
  }
  RmOptions six;
  six.magnets = 6;
  six.points = 2;
  EXPECT_FALSE(six.validate().has_value());
  RmOptions three;
  three.points = 3;
  EXPECT_EQ(three.validate()->text(), "points: must be 1, 2 or 4");
  EXPECT_EQ(three.validate()->member, &three.points);
}

}  // namespace
}  // namespace rimu
