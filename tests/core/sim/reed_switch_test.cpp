// The reed switch: closures at the magnets' angles, the locked closure, missed and spurious
// closures and contact bounce at their configured rates.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/sim/edge_train.hpp"
#include "core/sim/magnet_ring.hpp"
#include "core/sim/rotations.hpp"
#include "tests/core/sim/sim_test_support.hpp"

namespace rimu::sim {
namespace {

void expect_levels_alternate(const std::vector<SimEdge>& edges, bool initial_level) {
  bool level = initial_level;
  double t = -1.0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    ASSERT_EQ(edges[i].index, i);
    ASSERT_GE(edges[i].t_sim, t) << i;
    t = edges[i].t_sim;
    if (i == 0 && edges[i].kind == EdgeKind::initial) {
      level = edges[i].closed;
      continue;
    }
    ASSERT_NE(edges[i].closed, level) << "edge " << i << " does not change the level";
    level = edges[i].closed;
  }
}

TEST(MagnetRing, WindowsAndTransitions) {
  const MagnetRing ring({0.0, std::numbers::pi / 2, std::numbers::pi, 1.5 * std::numbers::pi}, 3.0 * deg_to_rad);
  EXPECT_EQ(ring.window_at(0.0), 0);
  EXPECT_EQ(ring.window_at(2.9 * deg_to_rad), 0);
  EXPECT_EQ(ring.window_at(-2.9 * deg_to_rad), 0);
  EXPECT_EQ(ring.window_at(3.1 * deg_to_rad), -1);
  EXPECT_EQ(ring.window_at(89.0 * deg_to_rad), 1);
  EXPECT_EQ(ring.window_at((720.0 + 181.0) * deg_to_rad), 2);
  EXPECT_EQ(ring.window_at(-88.0 * deg_to_rad), 3);
  // Constant rate across the edge of window 1 at 87°.
  PlatformState a{0.0, 86.9 * deg_to_rad, 100.0 * deg_to_rad, 0.0};
  PlatformState b{0.002, a.theta + 0.002 * a.rate, a.rate, 0.0};
  std::vector<MagnetRing::Transition> tr;
  ring.transitions(a, b, tr);
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_EQ(tr[0].from, -1);
  EXPECT_EQ(tr[0].to, 1);
  EXPECT_NEAR(tr[0].t, 0.1 / 100.0, 1e-10);
}

TEST(ReedSwitch, ClosureCentresLieOnTheMagnetAngles) {
  SimOptions o = test::quiet_options(30.0);
  o.platform.ripple = {{1, 0.02, 30.0}, {2, 0.01, 0.0}};  // the rate varies inside the window
  o.platform.mount_tilt_deg = 0.25;
  o.reed.angle_error_deg = {0.0, 0.4, -0.5, 0.2};
  const test::Run r = test::run(o);
  const std::vector<double> magnets = magnet_angles_rad(o.reed);
  int checked = 0, expected_magnet = 1;
  for (const SimClosure& c : r.closures) {
    if (c.partial || c.still) continue;
    ASSERT_TRUE(c.angle.has_value());
    ASSERT_TRUE(c.t_open.has_value());
    EXPECT_EQ(c.magnet, expected_magnet);
    expected_magnet = (expected_magnet + 1) % 4;
    const double err = wrap_pi(*c.angle - magnets[static_cast<std::size_t>(c.magnet)]) * rad_to_deg;
    EXPECT_LT(std::abs(err), 0.01) << "magnet " << c.magnet << " at " << c.centre();
    // The window is ±half width wide in angle.
    ++checked;
  }
  EXPECT_GT(checked, 40);  // ~12 turns
}

TEST(ReedSwitch, EdgesAreTheWindowBoundariesInContinuousTime) {
  SimOptions o = test::quiet_options(10.0);
  o.platform.ramp_s = 0.0;
  o.reed.initial_edge = true;
  const test::Run r = test::run(o);
  expect_levels_alternate(r.edges, false);
  // Constant 150 °/s after 1 s: magnet k's window opens at θ = k·90° − 3°.
  const double w = 150.0 * deg_to_rad;
  ASSERT_GE(r.edges.size(), 5u);
  EXPECT_EQ(r.edges[0].kind, EdgeKind::initial);
  EXPECT_TRUE(r.edges[0].closed);
  EXPECT_EQ(r.edges[0].t_sim, 0.0);
  // The locked closure opens only when the platform leaves magnet 0 (θ = 3°).
  EXPECT_FALSE(r.edges[1].closed);
  EXPECT_NEAR(r.edges[1].t_sim, 1.0 + 3.0 * deg_to_rad / w, 1e-9);
  EXPECT_TRUE(r.edges[2].closed);
  EXPECT_EQ(r.edges[2].magnet, 1);
  EXPECT_NEAR(r.edges[2].t_sim, 1.0 + 87.0 * deg_to_rad / w, 1e-9);
  EXPECT_NEAR(r.edges[3].t_sim, 1.0 + 93.0 * deg_to_rad / w, 1e-9);
  // The first closure record is the locked one: still, partial, no angle.
  ASSERT_FALSE(r.closures.empty());
  EXPECT_EQ(r.closures[0].magnet, 0);
  EXPECT_TRUE(r.closures[0].still);
  EXPECT_TRUE(r.closures[0].partial);
  EXPECT_FALSE(r.closures[0].angle.has_value());
  // Each later closure's edges are its truth times.
  for (std::size_t k = 1; k < r.closures.size() && 2 * k + 1 < r.edges.size(); ++k) {
    EXPECT_EQ(r.edges[2 * k].t_sim, r.closures[k].t_close);
    EXPECT_EQ(r.edges[2 * k + 1].t_sim, *r.closures[k].t_open);
  }
}

TEST(ReedSwitch, NoInitialEdgeWhenDisabled) {
  SimOptions o = test::quiet_options(5.0);
  o.reed.initial_edge = false;
  const test::Run r = test::run(o);
  ASSERT_FALSE(r.edges.empty());
  EXPECT_FALSE(r.edges[0].closed);  // the first edge opens the closure it started in
  EXPECT_EQ(r.edges[0].kind, EdgeKind::closure);
}

TEST(ReedSwitch, StopAndReverseInsideAWindowMarkTheClosureStill) {
  SimOptions o = test::quiet_options(12.0);
  o.platform.ramp_s = 0.0;
  o.platform.rate_dps = 90.0;
  // 90 °/s from t = 1: magnet 1 at t = 2. Stop at t = 2 (inside the window), reverse at 3.
  o.platform.changes = {{2.0, 0.0}, {3.0, -90.0}};
  const test::Run r = test::run(o);
  expect_levels_alternate(r.edges, false);
  ASSERT_GE(r.closures.size(), 3u);
  EXPECT_EQ(r.closures[1].magnet, 1);
  EXPECT_TRUE(r.closures[1].still);
  EXPECT_FALSE(r.closures[1].angle.has_value());
  // Turning back: the next magnet is 0 again.
  EXPECT_EQ(r.closures[2].magnet, 0);
  EXPECT_FALSE(r.closures[2].still);
  EXPECT_NEAR(wrap_pi(*r.closures[2].angle) * rad_to_deg, 0.0, 1e-6);
}

TEST(ReedSwitch, MissedClosuresAtTheConfiguredRate) {
  SimOptions o = test::quiet_options(200.0);
  o.sensor.rate_hz = 40.0;
  o.platform.rate_dps = 360.0;
  o.reed.miss_probability = 0.2;
  const test::Run r = test::run(o);
  int total = 0, missed = 0;
  for (const SimClosure& c : r.closures) {
    if (c.t_close == 0.0) continue;  // resting on magnet 0 at the start
    ++total;
    missed += c.missed;
  }
  ASSERT_GT(total, 700);
  const double p = static_cast<double>(missed) / total;
  EXPECT_NEAR(p, 0.2, 3.0 * std::sqrt(0.2 * 0.8 / total));
  // A missed closure has no edges: every edge pair belongs to a closure that happened.
  int closed_edges = 0;
  for (const SimEdge& e : r.edges) closed_edges += e.closed && e.kind == EdgeKind::closure;
  EXPECT_EQ(closed_edges, total - missed);
}

TEST(ReedSwitch, SpuriousClosuresAtTheConfiguredRate) {
  SimOptions o = test::quiet_options(300.0);
  o.sensor.rate_hz = 40.0;
  o.platform.locked_s = 300.0;  // never turns: only spurious closures after the first
  o.reed.angle_error_deg = {10.0, 0.0, 0.0, 0.0};  // and not resting on a magnet
  o.reed.spurious_rate_hz = 0.5;
  o.reed.spurious_duration_s = 0.01;
  const test::Run r = test::run(o);
  expect_levels_alternate(r.edges, false);
  int spurious = 0;
  for (const SimClosure& c : r.closures) {
    ASSERT_TRUE(c.spurious);
    ASSERT_EQ(c.magnet, -1);
    if (c.t_open) {
      EXPECT_NEAR(*c.t_open - c.t_close, 0.01, 1e-12);
    }
    ++spurious;
  }
  // Poisson, counted while none is active: mean λT/(1 + λd).
  const double mean = 0.5 * 300.0 / (1.0 + 0.5 * 0.01);
  EXPECT_NEAR(spurious, mean, 3.0 * std::sqrt(mean));
  EXPECT_EQ(r.edges.size(), static_cast<std::size_t>(2 * spurious) - (r.closures.back().t_open ? 0 : 1));
  for (const SimEdge& e : r.edges) EXPECT_EQ(e.kind, EdgeKind::spurious);
}

TEST(ReedSwitch, BounceAddsBurstsAtTheConfiguredRate) {
  SimOptions o = test::quiet_options(100.0);
  o.sensor.rate_hz = 40.0;
  o.reed.bounce_s = 0.002;
  o.reed.bounce_probability = 0.5;
  o.reed.bounce_max_pairs = 3;
  const test::Run r = test::run(o);
  expect_levels_alternate(r.edges, false);
  int real = 0, bounce = 0;
  double last_real = 0;
  for (const SimEdge& e : r.edges) {
    if (e.kind == EdgeKind::closure) {
      ++real;
      last_real = e.t_sim;
    } else if (e.kind == EdgeKind::bounce) {
      ++bounce;
      EXPECT_GT(e.t_sim, last_real);
      EXPECT_LT(e.t_sim, last_real + 0.002);
    }
  }
  ASSERT_GT(real, 300);
  // Half the edges bounce, with 1…3 pairs (mean 2): 2 extra edges per real edge on average.
  const double expected = real * 0.5 * 2.0 * 2.0;
  EXPECT_NEAR(bounce, expected, 0.1 * expected);
  // Bounce keeps the closure truth: real edges still mark the windows.
  int closures = 0;
  for (const SimClosure& c : r.closures) closures += !c.partial;
  EXPECT_NEAR(real, 2 * closures + 1, 2);
}

TEST(EdgeTrain, ALaterChangeCutsAPendingBurst) {
  EdgeTrain train({0.01, 1.0, 3}, Rng(1, RngStream::reed_bounce));
  train.start(0.0, false, true);  // open at the start: no initial edge
  train.set(1.0, true, EdgeKind::closure, 1);
  train.set(1.001, false, EdgeKind::spurious, -1);  // inside the first burst
  std::vector<SimEdge> out;
  train.take(10.0, out);
  expect_levels_alternate(out, false);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().kind, EdgeKind::closure);
  EXPECT_FALSE(out.back().closed);
  // What is left of the first burst lies before the cut; anything after is the second change.
  bool after_cut = false;
  for (const SimEdge& e : out) {
    if (e.t_sim >= 1.001) {
      if (!after_cut) {
        EXPECT_EQ(e.kind, EdgeKind::spurious);
      }
      after_cut = true;
    } else {
      EXPECT_FALSE(after_cut);
    }
  }
  // Nothing at or after a take() boundary leaks into the next take.
  train.set(20.0, true, EdgeKind::closure, 2);
  std::vector<SimEdge> first, second;
  train.take(20.0005, first);
  train.take(30.0, second);
  ASSERT_FALSE(first.empty());
  for (const SimEdge& e : first) EXPECT_LT(e.t_sim, 20.0005);
  for (const SimEdge& e : second) EXPECT_GE(e.t_sim, 20.0005);
  EXPECT_TRUE(second.empty() || second.back().closed);
  EXPECT_TRUE(train.level());
}

}  // namespace
}  // namespace rimu::sim
