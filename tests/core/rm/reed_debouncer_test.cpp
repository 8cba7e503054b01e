#include "core/rm/reed_debouncer.hpp"

#include <gtest/gtest.h>

namespace rimu {
namespace {

// The debouncer takes the time beside the edge (the engine's seconds).
ReedEdge edge(bool closed, std::uint32_t lost = 0) { return ReedEdge{0, closed, lost}; }

TEST(ReedDebouncer, ClosureIsFinalOnlyAfterTheBounceWindow) {
  ReedDebouncer d(0.003);
  d.push(edge(true, 0), 10.000);
  d.push(edge(false, 0), 10.020);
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
  for (double t : {10.0000, 10.0005, 10.0010}) d.push(edge(t != 10.0005, 0), t);  // close, open, close
  for (double t : {10.0190, 10.0195, 10.0200}) d.push(edge(t == 10.0195, 0), t);  // open, close, open
  const auto c = d.poll(10.030);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->t_close, 10.0000);
  EXPECT_DOUBLE_EQ(c->t_open, 10.0200);
  EXPECT_EQ(d.debounced(), 4u);
}

TEST(ReedDebouncer, NextClosureReleasesThePreviousOne) {
  ReedDebouncer d(0.003);
  d.push(edge(true, 0), 1.0);
  d.push(edge(false, 0), 1.1);
  d.push(edge(true, 0), 1.5);
  const auto c = d.poll(1.5);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->t_open, 1.1);
  EXPECT_TRUE(d.closed());
}

TEST(ReedDebouncer, LostOrDuplicatedEdgesMakeTheCentreUnknown) {
  ReedDebouncer d(0.003);
  d.push(edge(false, 0), 1.0);  // opening first: a closure that began before we listened
  EXPECT_FALSE(d.poll(2.0).has_value());
  d.push(edge(true, 0), 3.0);
  d.push(edge(true, 0), 3.5);  // the opening edge was lost
  auto c = d.poll(3.5);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->intact);
  d.push(edge(false, 2), 3.6);  // the source reports 2 lost edges
  c = d.poll(4.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->intact);
  EXPECT_EQ(d.lost(), 2u);
}

TEST(ReedDebouncer, FlushEndsThePendingClosure) {
  ReedDebouncer d(0.003);
  d.push(edge(true, 0), 1.0);
  d.push(edge(false, 0), 1.01);
  d.flush();
  EXPECT_TRUE(d.poll(1.011).has_value());
}

}  // namespace
}  // namespace rimu
