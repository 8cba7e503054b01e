// The simulator's random numbers: reproducible per seed, independent per stream, right moments.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/rng.hpp"

namespace rimu::sim {
namespace {

TEST(Rng, SameSeedAndStreamGiveTheSameSequence) {
  Rng a(42, RngStream::gyro), b(42, RngStream::gyro);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(Rng, StreamsAndSeedsDiffer) {
  Rng a(42, RngStream::gyro), b(42, RngStream::acc), c(43, RngStream::gyro);
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(), y = b.uniform(), z = c.uniform();
    same_ab += x == y;
    same_ac += x == z;
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(Rng, KnownFirstValuesPinTheTransforms) {
  // mt19937_64's 10000th output with the default seed is fixed by the standard.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ull);
  // Our uniform is the top 53 bits of the engine.
  Rng r(5489u);
  std::mt19937_64 ref(5489u);
  EXPECT_EQ(r.uniform(), static_cast<double>(ref() >> 11) * 0x1.0p-53);
}

TEST(Rng, MomentsOfTheDistributions) {
  Rng r(7, RngStream::reed_miss);
  constexpr int n = 200000;
  double s = 0, s2 = 0, e = 0, u = 0;
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
    e += r.exponential(4.0);
    u += r.uniform();
    hits += r.bernoulli(0.3);
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(e / n, 0.25, 0.003);
  EXPECT_NEAR(u / n, 0.5, 0.003);
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.3, 0.004);
}

TEST(Rng, BelowIsInRangeAndCoversIt) {
  Rng r(1, RngStream::reed_bounce);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const auto k = r.below(3);
    ASSERT_LT(k, 3u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 1000, 100);
}

}  // namespace
}  // namespace rimu::sim
