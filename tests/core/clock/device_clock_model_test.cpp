// DeviceClockModel and the lower-envelope fit on synthetic arrivals with a fixed seed.
#include "core/clock/device_clock_model.hpp"
#include "core/clock/lower_envelope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace rimu::clock {
namespace {

DeviceNs ns(double seconds) { return *from_seconds(seconds); }

TEST(LowerEnvelope, LineBelowAllPointsThroughTheHullEdgeAtTheMean) {
  // y = 1 + 0.5 x plus non-negative bumps; the two undelayed points are at x = 1 and x = 3.
  const std::vector<EnvelopePoint> pts{{0, 1.4}, {1, 1.5}, {2, 2.3}, {3, 2.5}, {4, 3.2}};
  const auto line = fit_lower_envelope(pts);
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->slope, 0.5, 1e-12);
  EXPECT_NEAR(line->at(0.0), 1.0, 1e-12);
  for (const auto& p : pts) {
    EXPECT_LE(line->at(p.x), p.y + 1e-12);
  }
}

TEST(LowerEnvelope, NeedsTwoDistinctTimes) {
  EXPECT_FALSE(fit_lower_envelope(std::vector<EnvelopePoint>{}).has_value());
  EXPECT_FALSE(fit_lower_envelope(std::vector<EnvelopePoint>{{1, 1}}).has_value());
  EXPECT_FALSE(fit_lower_envelope(std::vector<EnvelopePoint>{{1, 1}, {1, 2}}).has_value());
  const auto line = fit_lower_envelope(std::vector<EnvelopePoint>{{1, 2}, {1, 1}, {2, 3}});
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->slope, 2.0, 1e-12);  // through the lower of the two x = 1 points
}

TEST(LowerEnvelope, KeepsPrecisionAtLargeAbsoluteTimes) {
  std::vector<EnvelopePoint> pts;
  for (int i = 0; i < 100; ++i) {
    const double x = 4.0e5 + i;
    pts.push_back({x, -3.0e5 + 20e-6 * (x - 4.0e5) + ((i % 7 == 0) ? 0.0 : 1e-3)});
  }
  const auto line = fit_lower_envelope(pts);
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->slope, 20e-6, 1e-10);
  EXPECT_NEAR(line->at(4.0e5 + 50), -3.0e5 + 20e-6 * 50, 1e-9);
}

/// Synthetic arrivals: host = device + offset + drift·device + min_delay + Exp(mean_delay).
struct Synthetic {
  double offset = 12345.678;
  double drift = 0.0;
  double min_delay = 0.4e-3;
  double mean_delay = 2.0e-3;
  double rate_hz = 100.0;
  double device_start = 1000.0;
  double true_offset(double device_t) const {
    return offset + drift * (device_t - device_start) + min_delay;
  }
  /// Feeds `seconds` of arrivals; returns the smallest excess delay in the last `tail_s`.
  double feed(DeviceClockModel& model, double seconds, std::mt19937_64& rng, double tail_s) const {
    std::exponential_distribution<double> excess(1.0 / mean_delay);
    const auto n = static_cast<int>(seconds * rate_hz);
    double min_excess_tail = 1e9;
    for (int i = 0; i < n; ++i) {
      const double t = device_start + i / rate_hz;
      const double e = excess(rng);
      if (t >= device_start + seconds - tail_s) min_excess_tail = std::min(min_excess_tail, e);
      model.observe(ns(t), t + true_offset(t) + e);
    }
    return min_excess_tail;
  }
};

TEST(DeviceClockModel, RecoversTheOffsetWithinTheLeastDelay) {
  DeviceClockOptions o;
  o.estimate_drift = false;
  DeviceClockModel model(o);
  EXPECT_FALSE(model.ready());
  Synthetic s;
  std::mt19937_64 rng(42);
  const double least_excess = s.feed(model, 60.0, rng, o.offset_window_s);
  ASSERT_TRUE(model.ready());
  const double t_end = s.device_start + 60.0;
  const double err = model.offset_at(ns(t_end)) - s.true_offset(t_end);
  // The lower envelope sits on the least-delayed arrival: never below the true floor,
  // and above it by no more than the smallest excess delay in the window (+ rounding).
  EXPECT_GE(err, -1e-9);
  EXPECT_LE(err, least_excess + 1e-9);
  EXPECT_LT(err, 50e-6);  // with ~1000 arrivals in the window, a few µs in practice
  EXPECT_EQ(model.drift(), 0.0);
}

TEST(DeviceClockModel, RecoversDriftAndTracksTheOffset) {
  DeviceClockModel model;  // defaults: drift over 300 s
  Synthetic s;
  s.drift = 25e-6;  // 25 ppm: a cheap crystal
  std::mt19937_64 rng(7);
  s.feed(model, 600.0, rng, 10.0);
  ASSERT_TRUE(model.drift_ready());
  EXPECT_NEAR(model.drift(), s.drift, 0.2e-6);
  for (double t : {s.device_start + 590.0, s.device_start + 600.0}) {
    EXPECT_NEAR(model.offset_at(ns(t)), s.true_offset(t), 30e-6) << "t=" << t;
  }
  // Round trip host → device → host.
  const double device_t = s.device_start + 599.5;
  EXPECT_NEAR(to_seconds(model.to_device(model.to_host(ns(device_t)))), device_t, 1e-9);
  // A host-timed event that happened at device time d (no transport delay) maps to d
  // minus the least delay, which fixed_latency_s exists to remove.
  const double host_event = device_t + s.true_offset(device_t) - s.min_delay;
  EXPECT_NEAR(to_seconds(model.to_device(host_event)), device_t - s.min_delay, 40e-6);
}

TEST(DeviceClockModel, FixedLatencyIsRemovedFromTheOffset) {
  DeviceClockOptions o;
  o.estimate_drift = false;
  o.fixed_latency_s = 0.4e-3;
  DeviceClockModel model(o);
  Synthetic s;
  std::mt19937_64 rng(3);
  s.feed(model, 30.0, rng, 10.0);
  const double t = s.device_start + 30.0;
  EXPECT_NEAR(model.offset_at(ns(t)), s.offset, 50e-6);
}

TEST(DeviceClockModel, LargeDelaysDoNotMoveTheEstimate) {
  DeviceClockOptions o;
  o.estimate_drift = false;
  DeviceClockModel model(o);
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.01;
    const double delay = (i % 50 == 0) ? 0.001 : 0.001 + 0.2;  // mostly stalled by 200 ms
    model.observe(ns(t), t + 5.0 + delay);
  }
  EXPECT_NEAR(model.offset_at(ns(10.0)), 5.001, 1e-9);
}

TEST(DeviceClockModel, StartsOverWhenTheDeviceClockRestarts) {
  DeviceClockOptions o;
  o.estimate_drift = false;
  DeviceClockModel model(o);
  for (int i = 0; i < 100; ++i) model.observe(ns(500.0 + i * 0.01), 1000.0 + i * 0.01);
  EXPECT_NEAR(model.offset_at(ns(501.0)), 500.0, 1e-9);
  // The device reset: its time starts again near 0 while the host clock goes on.
  for (int i = 0; i < 100; ++i) model.observe(ns(i * 0.01), 1001.0 + i * 0.01);
  EXPECT_EQ(model.resets(), 1u);
  EXPECT_NEAR(model.offset_at(ns(0.5)), 1001.0, 1e-9);
  EXPECT_NEAR(to_seconds(model.to_device(1001.5)), 0.5, 1e-9);
}

TEST(DeviceClockModel, ValidateNamesTheField) {
  DeviceClockOptions o;
  EXPECT_TRUE(validate(o));
  o.offset_window_s = 0.1;
  EXPECT_EQ(validate(o).error().pointer, "/offset_window_s");
  EXPECT_EQ(validate(o).error().member, &o.offset_window_s);
  o = {};
  o.bucket_s = 0.0;
  EXPECT_EQ(validate(o).error().pointer, "/bucket_s");
}

}  // namespace
}  // namespace rimu::clock
