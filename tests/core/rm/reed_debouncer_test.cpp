#include "core/rm/reed_debouncer.hpp"

#include <gtest/gtest.h>

namespace rimu {
namespace {

TEST(ReedDebouncer, ClosureIsFinalOnlyAfterTheBounceWindow) {
  ReedDebouncer d(0.003);
  d.push({10.000, true, 0});
  d.push({10.020, false, 0});
  EXPECT_FALSE(d.poll(10.022).has_value());
  const auto c = d.poll(10.0231);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->t_close, 10.000);
  EXPECT_DOUBLE_EQ(c->t_open, 10.020);
  EXPECT_TRUE(c->intact);
  EXPECT_FALSE(d.poll(11.0).has_value());
}

TEST(ReedDebouncer, BounceAtBothEdgesMerges) {
  ReedDebouncer d(0.003);
  for (double t : {10.0000, 10.0005, 10.0010}) d.push({t, t != 10.0005, 0});  // close, open, close
  for (double t : {10.0190, 10.0195, 10.0200}) d.push({t, t == 10.0195, 0});  // open, close, open
  const auto c = d.poll(10.030);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->t_close, 10.0000);
  EXPECT_DOUBLE_EQ(c->t_open, 10.0200);
  EXPECT_EQ(d.debounced(), 4u);
}

TEST(ReedDebouncer, NextClosureReleasesThePreviousOne) {
  ReedDebouncer d(0.003);
  d.push({1.0, true, 0});
  d.push({1.1, false, 0});
  d.push({1.5, true, 0});
  const auto c = d.poll(1.5);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->t_open, 1.1);
  EXPECT_TRUE(d.closed());
}

TEST(ReedDebouncer, LostOrDuplicatedEdgesMakeTheCentreUnknown) {
  ReedDebouncer d(0.003);
  d.push({1.0, false, 0});  // opening first: a closure that began before we listened
  EXPECT_FALSE(d.poll(2.0).has_value());
  d.push({3.0, true, 0});
  d.push({3.5, true, 0});  // the opening edge was lost
  auto c = d.poll(3.5);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->intact);
  d.push({3.6, false, 2});  // the source reports 2 lost edges
  c = d.poll(4.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->intact);
  EXPECT_EQ(d.lost(), 2u);
}

TEST(ReedDebouncer, FlushEndsThePendingClosure) {
  ReedDebouncer d(0.003);
  d.push({1.0, true, 0});
  d.push({1.01, false, 0});
  d.flush();
  EXPECT_TRUE(d.poll(1.011).has_value());
}

}  // namespace
}  // namespace rimu
