// Segment: what a closed segment between two control points tells its consumers.
#include "core/rm/segment.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace rimu {
namespace {

TEST(Segment, RateIsTheKnownTurnOverTheDuration) {
  Segment s;
  s.phase = PhaseSegment{10.0, 10.6, 1.0, 2.6, 0.5 * std::numbers::pi, -0.5 * std::numbers::pi};
  EXPECT_EQ(s.t0(), 10.0);
  EXPECT_EQ(s.t1(), 10.6);
  EXPECT_NEAR(s.duration(), 0.6, 1e-15);
  EXPECT_NEAR(s.rate(), -0.5 * std::numbers::pi / 0.6, 1e-12) << "signed: the known turn's sign";
  s.phase.t1 = s.phase.t0;  // two control points at one time
  EXPECT_EQ(s.rate(), 0.0) << "no segment, no infinite rate";
}

}  // namespace
}  // namespace rimu
