// The platform model: RippleProfile (the rate profile r(θ), G and G⁻¹, load and relearn)
// and PlatformAngle (θ̂ between control points from them, its check).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/rm/platform_angle.hpp"
#include "core/rm/ripple_profile.hpp"
#include "core/units.hpp"

namespace rimu {
namespace {

/// A platform turning with dθ/dt = Ω(t)·r(θ), r = 1 + Σ (a_k cos kθ + b_k sin kθ), integrated
/// with RK4 in 1 ms steps; control points at the magnets (equally spaced).
struct Rotator {
  RippleProfile::Coefficients c = RippleProfile::Coefficients::Zero();
  double omega = 150.0 * deg_to_rad;
  double theta = 0.0, t = 0.0;
  std::function<double(double)> omega_at;  ///< Ω(t) when set

  Rotator() {
    c(0) = 1.0;
    c(1) = 0.012;   // a1
    c(2) = 0.016;   // b1
    c(3) = -0.004;  // a2
    c(6) = 0.002;   // b3
  }
  double r(double th) const {
    double v = c(0);
    for (int k = 1; k <= RippleProfile::kHarmonics; ++k)
      v += c(2 * k - 1) * std::cos(k * th) + c(2 * k) * std::sin(k * th);
    return v;
  }
  double w(double time) const { return omega_at ? omega_at(time) : omega; }
  double rate() const { return w(t) * r(theta); }
  void step(double h) {
    auto f = [&](double time, double th) { return w(time) * r(th); };
    const double k1 = f(t, theta), k2 = f(t + h / 2, theta + h / 2 * k1), k3 = f(t + h / 2, theta + h / 2 * k2),
                 k4 = f(t + h, theta + h * k3);
    theta += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
};

RippleProfile learned_from(const Rotator& rot, int revs) {
  RippleProfile p;
  Rotator r = rot;
  const double spacing = two_pi / 4;
  double next = spacing;
  while (r.theta < revs * two_pi) {
    for (int i = 0; i < 10; ++i) r.step(1e-3);  // 100 Hz samples
    p.add(r.theta, r.rate() / r.omega);
    if (r.theta >= next) {
      p.commit_segment(4);
      next += spacing;
    }
  }
  return p;
}

TEST(RippleProfile, LearnsTheRateProfileAndInvertsG) {
  Rotator rot;
  const RippleProfile p = learned_from(rot, 10);
  ASSERT_TRUE(p.valid());
  EXPECT_GE(p.revolutions(), 8);
  for (int i = 1; i < RippleProfile::kParams; ++i) EXPECT_NEAR(p.coefficients()(i), rot.c(i), 2e-4) << i;
  // G⁻¹(G(θ)) = θ over several turns, both signs; r(θ) = dθ/dG.
  for (double th = -3 * two_pi; th < 3 * two_pi; th += 0.0137) {
    EXPECT_NEAR(p.theta_of_g(p.g(th)), th, 1e-9) << th;
    const double h = 1e-6;
    EXPECT_NEAR(p.rate_factor(th), 2 * h / (p.g(th + h) - p.g(th - h)), 1e-5) << th;
  }
  // Without a profile: G(θ) = θ, a constant rate.
  const RippleProfile none;
  EXPECT_FALSE(none.valid());
  EXPECT_DOUBLE_EQ(none.g(1.234), 1.234);
  EXPECT_DOUBLE_EQ(none.theta_of_g(1.234), 1.234);
  EXPECT_DOUBLE_EQ(none.rate_factor(1.234), 1.0);
}

TEST(RippleProfile, FindsAClosuresCentreInTimeAlongTheProfile) {
  // A 10° closure on a platform with 5 % of ripple at 1/rev, turned both ways: the time at
  // which θ passes the magnet, from the edges' times alone. Its time midpoint is off by
  // Ω·r'·D²/8 (up to 0.011° of angle); along the profile it is not.
  Rotator rot;
  rot.c(1) = 0.03;
  rot.c(2) = -0.04;
  RippleProfile p;
  ASSERT_TRUE(p.load(rot.c, 20));
  const double h = 5.0 * deg_to_rad;
  double worst_mid = 0.0;
  for (const double sign : {1.0, -1.0}) {
    for (double m = 0.1; m < two_pi; m += 0.5) {
      Rotator r = rot;
      r.omega = sign * 150.0 * deg_to_rad;
      r.theta = m - sign * 2.0 * h;
      double t_close = NAN, t_mid = NAN, t_open = NAN, prev = r.theta;
      const double dt = 1e-5;
      while (std::isnan(t_open)) {
        r.step(dt);
        // The crossing's time, interpolated within the step.
        auto cross = [&](double& at, double a) {
          if (std::isnan(at) && (prev - a) * (r.theta - a) <= 0.0) at = r.t - dt * (r.theta - a) / (r.theta - prev);
        };
        cross(t_close, m - sign * h);
        cross(t_mid, m);
        cross(t_open, m + sign * h);
        prev = r.theta;
      }
      const double f = p.centre_fraction(m, sign * h);
      const double t_est = t_close + f * (t_open - t_close);
      const double w = std::abs(r.omega);
      EXPECT_NEAR(t_est, t_mid, 1e-6) << "sign " << sign << " magnet " << m;  // 0.00015° of angle
      worst_mid = std::max(worst_mid, std::abs(0.5 * (t_close + t_open) - t_mid) * w);
    }
  }
  EXPECT_GT(worst_mid, 0.008 * deg_to_rad);  // what the plain time midpoint would have taken
  // Without a profile, or without a width: the midpoint.
  EXPECT_DOUBLE_EQ(RippleProfile{}.centre_fraction(1.0, h), 0.5);
  EXPECT_DOUBLE_EQ(p.centre_fraction(1.0, 0.0), 0.5);
}

TEST(RippleProfile, LoadsSavedCoefficientsAndRefusesImpossibleOnes) {
  Rotator rot;
  RippleProfile p;
  EXPECT_TRUE(p.load(rot.c, 20));
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.revolutions(), 20);
  RippleProfile::Coefficients bad = rot.c;
  bad(1) = 0.6;  // r would leave [0.5, 1.5]
  RippleProfile q;
  EXPECT_FALSE(q.load(bad, 20));
  EXPECT_FALSE(q.valid());
  bad = rot.c;
  bad(0) = 0.9;  // not normalised
  EXPECT_FALSE(q.load(bad, 20));
  EXPECT_FALSE(q.load(rot.c, 0));
}

TEST(RippleProfile, RelearningKeepsTheOldProfileUntilTheNewOneIsBuilt) {
  Rotator rot;
  RippleProfile p = learned_from(rot, 10);
  const RippleProfile::Coefficients old = p.coefficients();
  p.relearn();
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.coefficients(), old);
  Rotator other = rot;
  other.c(1) = -0.01;
  other.c(2) = 0.0;
  Rotator r = other;
  double next = two_pi / 4;
  while (r.theta < 9 * two_pi) {
    for (int i = 0; i < 10; ++i) r.step(1e-3);
    p.add(r.theta, r.rate() / r.omega);
    if (r.theta >= next) {
      p.commit_segment(4);
      next += two_pi / 4;
    }
  }
  EXPECT_NEAR(p.coefficients()(1), -0.01, 2e-4);
  EXPECT_NEAR(p.coefficients()(2), 0.0, 2e-4);
}

/// Runs the rotator through `revs` revolutions with control points at the 4 magnets and
/// PlatformAngle predicting between them (100 Hz samples); returns the worst |θ̂ − θ| after
/// the first revolution, and the heading the outputs would integrate: ∫(ω_platform − θ̂') dt.
struct Rotation {
  double worst_theta = 0.0, worst_rate = 0.0;
  double heading = 0.0;  ///< Σ (true platform rate − θ̂')·dt
  double last_jump = 0.0;
  std::vector<double> misfit;  ///< misfit_rad at each control point
};
Rotation rotate(Rotator rot, const RippleProfile& profile, int revs, double cp_jitter_rad = 0.0, unsigned seed = 1) {
  Rotation out;
  PlatformAngle pa(4);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  const double spacing = two_pi / 4;
  int next_k = 1;
  double theta_prev_out = NAN;
  while (rot.theta < revs * two_pi) {
    // Integrate to the next 10 ms sample, catching a magnet crossing on the way (1 ms steps).
    for (int i = 0; i < 10; ++i) {
      const double before = rot.theta;
      rot.step(1e-3);
      if (rot.theta >= next_k * spacing) {
        // Closure centre in time by linear interpolation of θ inside the step, plus jitter.
        const double frac = (next_k * spacing - before) / (rot.theta - before);
        const double t_cp = rot.t - 1e-3 * (1.0 - frac) + cp_jitter_rad / rot.omega * n01(rng);
        const double before_out = pa.valid() ? pa.at(t_cp, profile).theta : NAN;
        const double alpha = std::fmod(next_k * spacing, two_pi);
        pa.on_control_point(t_cp, alpha, spacing, next_k > 1, before_out, profile);
        if (pa.valid() && std::isfinite(before_out))
          out.last_jump = std::abs(std::remainder(pa.at(t_cp, profile).theta - before_out, two_pi));
        out.misfit.push_back(pa.misfit_rad());
        ++next_k;
      }
    }
    if (!pa.valid()) continue;
    const PlatformAngle::Value v = pa.at(rot.t, profile);
    if (rot.theta > two_pi * 1.5) {
      out.worst_theta = std::max(out.worst_theta, std::abs(std::remainder(v.theta - rot.theta, two_pi)));
      out.worst_rate = std::max(out.worst_rate, std::abs(v.rate - rot.rate()));
      out.heading += (rot.rate() - v.rate) * 0.01;
    }
    theta_prev_out = v.theta;
  }
  (void)theta_prev_out;
  return out;
}

TEST(PlatformAngle, FollowsTheProfileBetweenControlPointsWithoutTheGyro) {
  Rotator rot;
  RippleProfile p;
  ASSERT_TRUE(p.load(rot.c, 64));
  const Rotation r = rotate(rot, p, 20);
  EXPECT_LT(r.worst_theta, 2e-5) << "θ̂ from the control points and the profile";
  EXPECT_LT(r.worst_rate, 2e-4 * rot.omega);
  // The outputs' heading: the rate of θ̂ integrates to the platform's turn (rectangle rule
  // on both at 100 Hz, so a few µrad).
  EXPECT_LT(std::abs(r.heading), 1e-4);
  EXPECT_LT(r.misfit.back(), 2e-5);
}

TEST(PlatformAngle, ARippleOfAsManyCyclesAsMagnetsIsLearnedThoughNoControlPointSeesIt) {
  // A 4-pole motor or a gear: harmonics 4 and 8 with four magnets take the same time over
  // every segment.
  Rotator rot;
  rot.c(7) = 0.004;    // a4
  rot.c(8) = -0.003;   // b4
  rot.c(15) = 0.0015;  // a8
  const RippleProfile p = learned_from(rot, 10);
  ASSERT_TRUE(p.valid());
  for (int i = 1; i < RippleProfile::kParams; ++i) EXPECT_NEAR(p.coefficients()(i), rot.c(i), 2e-4) << i;
  const Rotation r = rotate(rot, p, 20);
  EXPECT_LT(r.worst_theta, 3e-5);
  EXPECT_LT(r.misfit.back(), 2e-5);
  // Without those harmonics θ̂ wobbles by ≈ |(a4, b4)|/4 = 1.25 mrad, and the control points'
  // check hardly can: it sees only their products with the other harmonics in G = ∫dθ/r.
  RippleProfile::Coefficients low = rot.c;
  low(7) = low(8) = low(15) = 0.0;
  RippleProfile q;
  ASSERT_TRUE(q.load(low, 64));
  const Rotation rq = rotate(rot, q, 20);
  EXPECT_GT(rq.worst_theta, 1.0e-3);
  EXPECT_LT(rq.misfit.back(), 0.05 * rq.worst_theta);
}

TEST(PlatformAngle, WithoutAProfileTheRippleRemainsButTheHeadingDoesNotDrift) {
  Rotator rot;
  const RippleProfile none;
  const Rotation r = rotate(rot, none, 20);
  // A constant rate leaves the ripple's angle (≈ |r − 1|, 1 % here) …
  EXPECT_GT(r.worst_theta, 0.005);
  EXPECT_LT(r.worst_theta, 0.05);
  // … the check sees it …
  EXPECT_GT(r.misfit.back(), 0.003);
  // … and the prediction errors fade out instead of adding up: the heading stays within one e.
  EXPECT_LT(std::abs(r.heading), 0.05);
}

TEST(PlatformAngle, NoisyClosuresAddNoDriftOverManyRevolutions) {
  Rotator rot;
  RippleProfile p;
  ASSERT_TRUE(p.load(rot.c, 64));
  // 0.02° closure timing noise over 200 revolutions (800 control points): as a random walk
  // the heading would wander by √800 · 0.02° ≈ 0.6°; faded, it stays within a few e.
  const double jitter = 0.02 * deg_to_rad;
  const Rotation r = rotate(rot, p, 200, jitter, 7);
  EXPECT_LT(std::abs(r.heading), 5.0 * jitter);
  EXPECT_GT(r.misfit.back(), 0.5 * jitter);
  EXPECT_LT(r.misfit.back(), 4.0 * jitter);
}

TEST(PlatformAngle, ASpeedChangeIsSeenByTheCheckAndForgottenARevolutionAfter) {
  Rotator rot;
  rot.omega_at = [](double t) {  // 150 °/s, then down to 120 °/s over 2 s from t = 10 s
    const double a = 150.0 * deg_to_rad, b = 120.0 * deg_to_rad;
    return t < 10.0 ? a : t < 12.0 ? a + (b - a) * (t - 10.0) / 2.0 : b;
  };
  RippleProfile p;
  ASSERT_TRUE(p.load(rot.c, 64));
  const Rotation r = rotate(rot, p, 14);
  double peak = 0.0;
  for (double m : r.misfit) peak = std::max(peak, m);
  EXPECT_GT(peak, 0.2 * deg_to_rad) << "the ramp misfits";
  EXPECT_LT(r.misfit.back(), 0.001 * deg_to_rad) << "steady again: one revolution later the check is clean";
  // θ̂ never jumps at a control point by more than what the fade takes over.
  EXPECT_LT(r.last_jump, 1e-9);
}

TEST(PlatformAngle, RevolutionRateIsTheMeanOverAWholeTurn) {
  Rotator rot;
  RippleProfile none;
  PlatformAngle pa(4);
  const double spacing = two_pi / 4;
  // Segments of a rippled platform: each has its own mean rate, a whole turn the true one.
  const double T[4] = {0.55, 0.62, 0.65, 0.58};
  double t = 0.0;
  for (int k = 0; k <= 4; ++k) {
    EXPECT_EQ(pa.revolution_rate(), 0.0);
    pa.on_control_point(t, std::fmod(k * spacing, two_pi), spacing, k > 0, NAN, none);
    t += T[k % 4];
  }
  EXPECT_NEAR(pa.revolution_rate(), two_pi / (T[0] + T[1] + T[2] + T[3]), 1e-12);
}

TEST(PlatformAngle, ASpeedChangeIsNotSteadyAndTheNewestSegmentGivesTheRate) {
  RippleProfile none;
  PlatformAngle pa(4);
  const double spacing = two_pi / 4;
  // A rippled platform (segments 0.55–0.65 s) at a steady speed for 3 revolutions, then 20 %
  // slower from segment 12 on.
  const double T[4] = {0.55, 0.62, 0.65, 0.58};
  double t = 0.0;
  int k = 0;
  auto step = [&](double slow) {
    pa.on_control_point(t, std::fmod(k * spacing, two_pi), spacing, k > 0, NAN, none);
    t += T[k % 4] * slow;
    ++k;
  };
  while (k <= 12) step(1.0);
  EXPECT_TRUE(pa.rate_steady()) << "the ripple changes the segments, not the revolution";
  EXPECT_GE(pa.steady_points(), 4);
  step(1.25);  // the control point that closes the first slow segment
  step(1.25);
  EXPECT_FALSE(pa.rate_steady());
  EXPECT_EQ(pa.steady_points(), 0);
  // θ̂ advances with the newest segment's rate (slow), not the revolution's mean (mixed):
  // half a segment on, θ̂ has moved by half that segment's turn.
  const double t_cp = t - T[(k - 1) % 4] * 1.25;
  const double half = 0.5 * T[(k - 1) % 4] * 1.25;
  EXPECT_NEAR(pa.at(t_cp + half, none).theta - std::fmod((k - 1) * spacing, two_pi),
              0.5 * spacing * T[(k - 1) % 4] / T[(k - 2) % 4], 1e-9);
  // A whole revolution of slow segments later the revolution's rate holds again.
  for (int i = 0; i < 5; ++i) step(1.25);
  EXPECT_TRUE(pa.rate_steady());
  EXPECT_NEAR(pa.revolution_rate(), two_pi / (1.25 * (T[0] + T[1] + T[2] + T[3])), 1e-12);
}

}  // namespace
}  // namespace rimu
