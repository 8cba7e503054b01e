#include "core/device_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rimu {
namespace {

TEST(DeviceTime, SampleTimeFineConvertsExactly) {
  EXPECT_EQ(from_sample_time_fine(0), 0);
  EXPECT_EQ(from_sample_time_fine(1), 100'000);
  EXPECT_EQ(from_sample_time_fine(4562336), 456'233'600'000);
  // Past the 32-bit wrap, and the largest tick count that fits: still exact.
  EXPECT_EQ(from_sample_time_fine((std::int64_t{1} << 32) + 7), ((std::int64_t{1} << 32) + 7) * 100'000);
  const std::int64_t max_ticks = device_ns_max / 100'000;
  EXPECT_EQ(from_sample_time_fine(max_ticks), max_ticks * 100'000);
  // Beyond: saturated, never an overflow.
  EXPECT_EQ(from_sample_time_fine(max_ticks + 1), device_ns_max);
  EXPECT_EQ(from_sample_time_fine(std::numeric_limits<std::int64_t>::max()), device_ns_max);
  EXPECT_EQ(from_sample_time_fine(std::numeric_limits<std::int64_t>::min()), device_ns_min);
  // Seconds as the wire formats print them: the same double as ticks / 10 000.
  for (const std::int64_t ticks : {std::int64_t{1}, std::int64_t{123456}, std::int64_t{4294967295}, std::int64_t{90071992547}})
    EXPECT_EQ(to_seconds(from_sample_time_fine(ticks)), static_cast<double>(ticks) / 10000.0) << ticks;
}

TEST(DeviceTime, FromSecondsRoundsSaturatesAndRejectsNonFinite) {
  EXPECT_EQ(from_seconds(1.5), 1'500'000'000);
  EXPECT_EQ(from_seconds(-0.25), -250'000'000);
  EXPECT_EQ(from_seconds(1e-9 * 0.6), 1);  // to the nearest ns
  EXPECT_EQ(from_seconds(1e-9 * 0.4), 0);
  EXPECT_EQ(from_seconds(9.3e9), device_ns_max);  // > 292 years
  EXPECT_EQ(from_seconds(1.5e15), device_ns_max);
  EXPECT_EQ(from_seconds(-1e300), device_ns_min);
  EXPECT_FALSE(from_seconds(std::nan("")).has_value());
  EXPECT_FALSE(from_seconds(std::numeric_limits<double>::infinity()).has_value());
  EXPECT_FALSE(from_seconds(-std::numeric_limits<double>::infinity()).has_value());
}

TEST(DeviceTime, DifferencesKeepNanosecondsAtAnyTime) {
  const DeviceNs far = device_ns_max - 10 * ns_per_second;  // 292 years in
  EXPECT_DOUBLE_EQ(seconds_between(far, far + 100'000), 1e-4);  // one SampleTimeFine tick
  EXPECT_DOUBLE_EQ(seconds_between(far + 100'000, far), -1e-4);
  EXPECT_DOUBLE_EQ(seconds_between(far, far + 1), 1e-9);
  // A difference beyond the range saturates instead of overflowing.
  EXPECT_EQ(seconds_between(device_ns_min, device_ns_max), to_seconds(device_ns_max));
  EXPECT_EQ(seconds_between(device_ns_max, device_ns_min), to_seconds(device_ns_min));
  // Back onto the axis: rounded to the ns, saturated, NaN changes nothing.
  EXPECT_EQ(add_seconds(far, 1e-4), far + 100'000);
  EXPECT_EQ(add_seconds(far, 1e-4 + 0.4e-9), far + 100'000);
  EXPECT_EQ(add_seconds(far, 20.0), device_ns_max);
  EXPECT_EQ(add_seconds(device_ns_min + 5, -1.0), device_ns_min);
  EXPECT_EQ(add_seconds(far, std::numeric_limits<double>::infinity()), device_ns_max);
  EXPECT_EQ(add_seconds(far, -std::numeric_limits<double>::infinity()), device_ns_min);
  EXPECT_EQ(add_seconds(far, std::nan("")), far);
  EXPECT_EQ(add_ns(far, 10 * ns_per_second), device_ns_max);  // exactly the end
  EXPECT_EQ(add_ns(far, 11 * ns_per_second), device_ns_max);
  EXPECT_EQ(add_ns(device_ns_min + 1, -2), device_ns_min);
  EXPECT_EQ(add_ns(-5, 3), -2);
}

}  // namespace
}  // namespace rimu
