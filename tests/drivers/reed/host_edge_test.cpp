// Host-timed edges onto the device time axis through the clock model.
#include "drivers/reed/host_edge.hpp"

#include <gtest/gtest.h>

namespace rimu::reed {
namespace {

TEST(HostEdge, MapsThroughTheClockModel) {
  clock::DeviceClockOptions o;
  o.estimate_drift = false;
  clock::DeviceClockModel model(o);
  HostEdge edge;
  edge.host_ns = 5'000'250'000'000;  // 5000.25 s on CLOCK_MONOTONIC
  edge.closed = true;
  edge.lost_before = 3;
  EXPECT_FALSE(to_reed_edge(edge, model).has_value());  // no sample seen yet
  // Samples whose least-delayed arrivals are 4000 s + 1 ms after their device time.
  for (int i = 0; i < 200; ++i) {
    const double t = 1000.0 + i * 0.01;
    model.observe(*from_seconds(t), t + 4000.0 + 0.001 + ((i % 10 == 0) ? 0.0 : 0.003));
  }
  const auto mapped = to_reed_edge(edge, model);
  ASSERT_TRUE(mapped.has_value());
  EXPECT_NEAR(to_seconds(mapped->t_ns), 1000.25 - 0.001, 1e-6);
  EXPECT_TRUE(mapped->closed);
  EXPECT_EQ(mapped->lost_before, 3u);
}

}  // namespace
}  // namespace rimu::reed
