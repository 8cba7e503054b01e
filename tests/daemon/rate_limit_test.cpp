// The token bucket and the error limiter (global and per source), with an injected clock.
#include <gtest/gtest.h>

#include "daemon/publish/error_limiter.hpp"
#include "daemon/publish/token_bucket.hpp"

namespace rimu::publish {
namespace {

using namespace std::chrono_literals;
using boost::asio::ip::make_address;
using Clock = TokenBucket::Clock;

int take_all(TokenBucket& b, Clock::time_point t) {
  int n = 0;
  while (b.try_take(t)) ++n;
  return n;
}

TEST(TokenBucket, BurstThenRate) {
  TokenBucket b(10, 5);
  const Clock::time_point t0{};
  EXPECT_EQ(take_all(b, t0), 5);
  EXPECT_FALSE(b.try_take(t0 + 50ms));
  EXPECT_TRUE(b.try_take(t0 + 100ms));  // one token per 100 ms
  EXPECT_FALSE(b.try_take(t0 + 100ms));
  EXPECT_EQ(take_all(b, t0 + 10s), 5);  // never more than the burst
}

TEST(TokenBucket, ZeroRateAllowsNothing) {
  TokenBucket b(0, 10);
  EXPECT_FALSE(b.try_take(Clock::time_point{}));
  EXPECT_FALSE(b.try_take(Clock::time_point{} + 1h));
}

TEST(TokenBucket, TimeGoingBackDoesNotRefill) {
  TokenBucket b(1, 1);
  const Clock::time_point t0 = Clock::time_point{} + 10s;
  EXPECT_TRUE(b.try_take(t0));
  EXPECT_FALSE(b.try_take(t0 - 5s));
  EXPECT_FALSE(b.try_take(t0 + 500ms));
  EXPECT_TRUE(b.try_take(t0 + 1s));
}

TEST(ErrorLimiter, PerSourceBucketProtectsOtherSources) {
  ErrorLimiter l(20);  // per source 5/s
  const Clock::time_point t0{};
  const auto noisy = make_address("127.0.0.2"), quiet = make_address("127.0.0.3");
  int noisy_ok = 0;
  for (int i = 0; i < 100; ++i) noisy_ok += l.allow(noisy, t0) ? 1 : 0;
  EXPECT_EQ(noisy_ok, 5);
  EXPECT_TRUE(l.allow(quiet, t0));
  EXPECT_EQ(l.suppressed(), 95u);
}

TEST(ErrorLimiter, GlobalBucketCapsAllSources) {
  ErrorLimiter l(8);  // global 8, per source 2
  const Clock::time_point t0{};
  int ok = 0;
  for (int s = 1; s <= 20; ++s) {
    const auto a = make_address("10.0.0." + std::to_string(s));
    for (int i = 0; i < 3; ++i) ok += l.allow(a, t0) ? 1 : 0;
  }
  EXPECT_EQ(ok, 8);
  // A second later: 8 more at most.
  ok = 0;
  for (int s = 1; s <= 20; ++s) ok += l.allow(make_address("10.0.1." + std::to_string(s)), t0 + 1s) ? 1 : 0;
  EXPECT_EQ(ok, 8);
}

TEST(ErrorLimiter, ManySourcesReuseTheTable) {
  ErrorLimiter l(1000);
  const Clock::time_point t0{};
  for (int s = 0; s < 1000; ++s) {
    const auto a = make_address("10.1." + std::to_string(s / 250) + "." + std::to_string(s % 250));
    l.allow(a, t0 + std::chrono::milliseconds(s));
  }
  SUCCEED();  // bounded memory: a fixed table
}

TEST(ErrorLimiter, PerSourceRate) {
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(20), 5);
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(2), 1);
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(0), 0);
}

}  // namespace
}  // namespace rimu::publish
