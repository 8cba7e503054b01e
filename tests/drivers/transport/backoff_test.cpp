// The reconnect schedule as a pure function.
#include "drivers/transport/backoff.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace rimu::transport {
namespace {

using std::chrono::milliseconds;

TEST(Backoff, DoublesFromInitialUpToTheCap) {
  BackoffOptions o;
  o.initial = milliseconds(100);
  o.max = milliseconds(1000);
  std::vector<long> got;
  for (std::uint32_t a = 0; a < 7; ++a) got.push_back(static_cast<long>(backoff_delay(o, a).count()));
  EXPECT_EQ(got, (std::vector<long>{100, 200, 400, 800, 1000, 1000, 1000}));
}

TEST(Backoff, DefaultsAndOtherFactors) {
  const BackoffOptions defaults;
  EXPECT_EQ(backoff_delay(defaults, 0), milliseconds(250));
  EXPECT_EQ(backoff_delay(defaults, 1), milliseconds(500));
  EXPECT_EQ(backoff_delay(defaults, 5), milliseconds(8000));
  EXPECT_EQ(backoff_delay(defaults, 6), milliseconds(10000));
  EXPECT_FALSE(defaults.max_retries.has_value());

  BackoffOptions flat;
  flat.initial = milliseconds(50);
  flat.max = milliseconds(50);
  flat.factor = 1.0;
  EXPECT_EQ(backoff_delay(flat, 0), milliseconds(50));
  EXPECT_EQ(backoff_delay(flat, 100), milliseconds(50));

  BackoffOptions slow;
  slow.initial = milliseconds(100);
  slow.max = milliseconds(100000);
  slow.factor = 1.5;
  EXPECT_EQ(backoff_delay(slow, 2), milliseconds(225));
}

TEST(Backoff, HugeAttemptCountsStayAtTheCap) {
  BackoffOptions o;
  EXPECT_EQ(backoff_delay(o, 4'000'000'000u), o.max);
}

TEST(Backoff, ValidateNamesTheField) {
  BackoffOptions o;
  EXPECT_TRUE(validate(o));
  o.max = milliseconds(10);
  EXPECT_EQ(validate(o).error().text(), "/max: must be >= initial");
  EXPECT_EQ(validate(o).error().member, &o.max);
  o = {};
  o.factor = 0.5;
  EXPECT_EQ(validate(o).error().text(), "/factor: must be a finite value >= 1");
}

}  // namespace
}  // namespace rimu::transport
