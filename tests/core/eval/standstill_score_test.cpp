#include "core/eval/standstill_score.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rimu::eval {
namespace {

TEST(MotionTimeline, PiecewiseConstantAndUnknownBeforeTheFirstChange) {
  MotionTimeline tl;
  tl.set(10.0, Motion::standing);
  tl.set(20.0, Motion::standing);  // no change: kept as one
  tl.set(30.0, Motion::moving);
  EXPECT_EQ(tl.at(5.0), Motion::unknown);
  EXPECT_EQ(tl.at(10.0), Motion::standing);
  EXPECT_EQ(tl.at(29.999), Motion::standing);
  EXPECT_EQ(tl.at(30.0), Motion::moving);
  EXPECT_EQ(tl.change_times().size(), 2u);
  EXPECT_DOUBLE_EQ(tl.first(Motion::moving, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(tl.first(Motion::standing, 12.0), 12.0);
  EXPECT_TRUE(std::isnan(tl.first(Motion::standing, 31.0)));
  // A change at the same time replaces the state from there on.
  tl.set(30.0, Motion::standing);
  EXPECT_EQ(tl.at(40.0), Motion::standing);
  EXPECT_EQ(tl.change_times().size(), 1u);
}

TEST(StandstillScore, CountsSecondsAndIntervalsOfEachKind) {
  // Truth: stands 0–100, moves 100–200, stands 200–230, moves 230–300.
  MotionTimeline truth;
  truth.set(0, Motion::standing);
  truth.set(100, Motion::moving);
  truth.set(200, Motion::standing);
  truth.set(230, Motion::moving);
  // Detector: unknown until 5, standing until 102 (2 s false), moving until 210 (10 s
  // missed), standing 210–240 (10 s false), moving 240–250, standing 250–251 (1 s false),
  // moving after.
  MotionTimeline det;
  det.set(5, Motion::standing);
  det.set(102, Motion::moving);
  det.set(210, Motion::standing);
  det.set(240, Motion::moving);
  det.set(250, Motion::standing);
  det.set(251, Motion::moving);
  const StandstillScore s = score_standstill(truth, det, 0, 300);
  EXPECT_DOUBLE_EQ(s.span_s, 300);
  EXPECT_DOUBLE_EQ(s.truth_standing_s, 130);
  EXPECT_DOUBLE_EQ(s.truth_moving_s, 170);
  EXPECT_DOUBLE_EQ(s.unknown_s, 5);
  EXPECT_DOUBLE_EQ(s.missed_s, 10);
  EXPECT_EQ(s.missed_n, 1);
  // 100–102, then 230–240 (contiguous with the standing 210–230 that is right), 250–251.
  EXPECT_DOUBLE_EQ(s.false_s, 2 + 10 + 1);
  EXPECT_EQ(s.false_n, 3);
  // A window cuts the intervals.
  const StandstillScore w = score_standstill(truth, det, 205, 245);
  EXPECT_DOUBLE_EQ(w.missed_s, 5);
  EXPECT_EQ(w.missed_n, 1);
  EXPECT_DOUBLE_EQ(w.false_s, 10);
  EXPECT_EQ(w.false_n, 1);
  EXPECT_DOUBLE_EQ(w.unknown_s, 0);
}

TEST(StandstillScore, APerfectDetectorScoresZero) {
  MotionTimeline truth, det;
  for (int k = 0; k < 10; ++k) {
    const Motion m = k % 2 ? Motion::moving : Motion::standing;
    truth.set(10.0 * k, m);
    det.set(10.0 * k, m);
  }
  const StandstillScore s = score_standstill(truth, det, 0, 100);
  EXPECT_EQ(s.missed_s, 0);
  EXPECT_EQ(s.false_s, 0);
  EXPECT_EQ(s.missed_n + s.false_n, 0);
  EXPECT_DOUBLE_EQ(s.truth_standing_s, 50);
}

}  // namespace
}  // namespace rimu::eval
