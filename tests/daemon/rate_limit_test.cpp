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
  // Global 1000/s (burst 1000), per source 250/s (burst 250). The clock moves 1 ns a call
  // in the eviction part, so no bucket refills by even one token there.
  ErrorLimiter l(1000);
  ASSERT_DOUBLE_EQ(ErrorLimiter::per_source_rate(1000), 250);
  Clock::time_point t{};
  const auto next = [&t] { return t += 1ns; };
  const auto addr = [](int s) { return make_address("10.1." + std::to_string(s / 250) + "." + std::to_string(s % 250)); };

  // Far more sources than the table holds, 1 ms apart (the global bucket refills one a
  // call): each new source gets its own fresh bucket, also once the table has wrapped.
  int allowed = 0;
  for (int s = 0; s < 1000; ++s) allowed += l.allow(addr(s), t += 1ms) ? 1 : 0;
  EXPECT_EQ(allowed, 1000);
  EXPECT_EQ(l.suppressed(), 0u);
  t += 10s;  // every bucket full again

  // A source that has used up its own bucket stays limited while the table remembers it…
  const auto noisy = make_address("192.0.2.1");
  int noisy_ok = 0;
  for (int i = 0; i < 300; ++i) noisy_ok += l.allow(noisy, next()) ? 1 : 0;
  ASSERT_EQ(noisy_ok, 250);
  // …also with the table just full (the noisy source and 63 others)…
  for (int s = 0; s < static_cast<int>(ErrorLimiter::max_sources) - 1; ++s)
    EXPECT_TRUE(l.allow(make_address("198.51.100." + std::to_string(s)), next())) << s;
  EXPECT_FALSE(l.allow(noisy, next()));
  // …and when one more source comes: the least recently seen entry goes, not the noisy one.
  EXPECT_TRUE(l.allow(make_address("203.0.113.1"), next()));
  EXPECT_FALSE(l.allow(noisy, next()));
  // The 63 older entries and the newcomer are now all older than the noisy source: 64
  // new sources replace every entry in turn, and the noisy source's is the last to go.
  for (int s = 0; s < static_cast<int>(ErrorLimiter::max_sources); ++s)
    EXPECT_TRUE(l.allow(make_address("203.0.113." + std::to_string(100 + s)), next())) << s;
  // Forgotten, it starts over with a full bucket, and is limited again after it.
  noisy_ok = 0;
  for (int i = 0; i < 300; ++i) noisy_ok += l.allow(noisy, next()) ? 1 : 0;
  EXPECT_EQ(noisy_ok, 250);
  EXPECT_EQ(l.suppressed(), 50u + 1u + 1u + 50u);

  // The limiter still limits overall: the global bucket caps every source together.
  t += 10s;
  allowed = 0;
  for (int s = 0; s < 2000; ++s) allowed += l.allow(addr(s), next()) ? 1 : 0;
  EXPECT_EQ(allowed, 1000);
}

TEST(ErrorLimiter, PerSourceRate) {
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(20), 5);
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(2), 1);
  EXPECT_DOUBLE_EQ(ErrorLimiter::per_source_rate(0), 0);
}

}  // namespace
}  // namespace rimu::publish
