// The axial accelerometer's error on a horizontal axis from standstills at different tilts
// (TiltedGravityFit, issue 19 item 4): what the tilts tell, what one tilt cannot, and motion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/earth_model.hpp"
#include "core/rm/axial_accelerometer.hpp"
#include "core/rm/tilted_gravity_fit.hpp"
#include "core/units.hpp"

namespace rimu::test {
namespace {

RmOptions tilted_site() {
  RmOptions o;
  o.latitude_deg = 50.45;
  return o;
}

/// A standing block's (f_z, h) as read: the axis at elevation α, the axial error e, the
/// in-plane common scale s, white noise over `seconds` on each component.
struct TiltedBlock {
  double f_z, h;
};
TiltedBlock tilted_block(double gamma, double alpha, double e, double s, double seconds, double n,
                         std::mt19937_64& rng) {
  std::normal_distribution<double> w(0.0, n / std::sqrt(seconds));
  const double fx = (1.0 + s) * gamma * std::cos(alpha) + w(rng), fy = w(rng);
  return {gamma * std::sin(alpha) + e + w(rng), std::hypot(fx, fy)};
}

// A sweep of 40 drawn sensors (e from the turn-on spread, s up to ±0.1 %), each standing six
// times at a road's grades (uniform within ±3°), three 12 s blocks a stop: the estimate is
// informed, within 4σ of the truth on every draw, and its σ is honest.
TEST(TiltedGravityFit, StandstillsAtDifferentTiltsTellTheAxialErrorFromTheInPlaneScale) {
  const RmOptions o = tilted_site();
  const double gamma = site_gravity(o);
  std::mt19937_64 rng(19);
  std::normal_distribution<double> bias(0.0, o.acc_bias_spread);
  std::uniform_real_distribution<double> scale(-1e-3, 1e-3), grade(-3.0 * deg_to_rad, 3.0 * deg_to_rad);
  double sum_z2 = 0.0, sum_err2 = 0.0;
  const int draws = 40;
  for (int d = 0; d < draws; ++d) {
    const double e = bias(rng), s = scale(rng);
    TiltedGravityFit fit(gamma, o);
    double t = 0.0;
    for (int stop = 0; stop < 6; ++stop, t += 60.0) {
      const double alpha = grade(rng);
      for (int b = 0; b < 3; ++b, t += 12.0) {
        const TiltedBlock x = tilted_block(gamma, alpha, e, s, 12.0, o.acc_noise_density, rng);
        ASSERT_TRUE(fit.add(x.f_z, x.h, 12.0, t)) << d;
      }
    }
    ASSERT_TRUE(fit.informed()) << d << ": σ " << fit.axial_sigma();
    const double err = fit.axial() - e;
    EXPECT_LT(std::abs(err), 4.0 * fit.axial_sigma()) << d;
    sum_z2 += err * err / (fit.axial_sigma() * fit.axial_sigma());
    sum_err2 += err * err;
    EXPECT_NEAR(fit.seconds(), 6 * 3 * 12.0, 1e-9);
  }
  const double z_rms = std::sqrt(sum_z2 / draws), err_rms = std::sqrt(sum_err2 / draws);
  EXPECT_GT(z_rms, 0.6);
  EXPECT_LT(z_rms, 1.5);
  EXPECT_LT(err_rms, 0.3 * o.acc_bias_spread) << "0.6 mg of the 2 mg turn-on spread";
}

// Every standstill at the same tilt (a level road): the one equation is the in-plane scale's,
// and the axial error stays at its prior, also when the site's gravity is off by 0.05 mg.
TEST(TiltedGravityFit, AtOneTiltTheAxialErrorStaysUnknown) {
  const RmOptions o = tilted_site();
  const double gamma = site_gravity(o);
  std::mt19937_64 rng(7);
  for (const double alpha_deg : {0.0, 0.25, 2.0}) {
    TiltedGravityFit fit(gamma, o);
    for (int b = 0; b < 40; ++b) {
      const TiltedBlock x = tilted_block(gamma + 5e-4, alpha_deg * deg_to_rad, 0.03, 7e-4, 12.0, o.acc_noise_density, rng);
      ASSERT_TRUE(fit.add(x.f_z, x.h, 12.0, 30.0 * b));
    }
    EXPECT_FALSE(fit.informed()) << alpha_deg;
    EXPECT_GT(fit.axial_sigma(), 0.9 * fit.prior_sigma()) << alpha_deg;
    EXPECT_LT(std::abs(fit.axial()), 0.1 * fit.prior_sigma()) << alpha_deg;
  }
}

// A block whose |f| says the vehicle accelerates (5 mg beyond what the estimate allows) is
// refused and changes nothing; bad input neither.
TEST(TiltedGravityFit, AnAccelerationIsRefused) {
  const RmOptions o = tilted_site();
  const double gamma = site_gravity(o);
  std::mt19937_64 rng(3);
  TiltedGravityFit fit(gamma, o);
  for (int b = 0; b < 10; ++b) {
    const TiltedBlock x = tilted_block(gamma, (b % 2 ? 2.0 : -1.0) * deg_to_rad, 0.01, 0.0, 12.0, o.acc_noise_density, rng);
    ASSERT_TRUE(fit.add(x.f_z, x.h, 12.0, 30.0 * b));
  }
  const double e = fit.axial(), sigma = fit.axial_sigma();
  const TiltedBlock moving = tilted_block(gamma + 0.05, 1.0 * deg_to_rad, 0.01, 0.0, 12.0, o.acc_noise_density, rng);
  EXPECT_FALSE(fit.add(moving.f_z, moving.h, 12.0, 400.0));
  EXPECT_EQ(fit.refused(), 1);
  EXPECT_FALSE(fit.add(NAN, gamma, 12.0, 410.0));
  EXPECT_FALSE(fit.add(0.1, gamma, -1.0, 420.0));
  EXPECT_EQ(fit.axial(), e);
  EXPECT_EQ(fit.axial_sigma(), sigma);
}

// Through AxialAccelerometer on a horizontal axis: `unobservable` while the standstills share
// one tilt, then the estimate applied once two tilts 3° apart have told it (`now`), or kept
// for the next start with this run's correction unchanged (`next_start`, the default).
TEST(TiltedGravityFit, AHorizontalAxisTakesTheErrorOnceTheStandstillsTiltsDiffer) {
  RmOptions o = tilted_site();
  EXPECT_EQ(o.axial_acc_tilted, TiltedAxialAcc::next_start);
  o.axial_acc_tilted = TiltedAxialAcc::now;
  AxialAccelerometer a(o);
  const double gamma = a.gravity(), e = 0.0294;  // 3 mg
  double t = 0.0;
  // Standing 60 s (2.4 s revolutions of four 0.6 s segments), each segment corrected by the
  // estimate applied, the in-plane force by its common scale (0.07 %, as InPlaneScale applies).
  const auto stand = [&](double alpha_deg) {
    std::optional<double> last;
    const double alpha = alpha_deg * deg_to_rad;
    for (int k = 0; k < 100; ++k, t += 0.6) {
      const Eigen::Vector3d f(gamma * std::cos(alpha) * (1.0 + 7e-4) / (1.0 + 5e-4), 0.0,
                              gamma * std::sin(alpha) + e - a.value());
      if (const auto c = a.add(f, 0.6, false, t, 5e-4)) last = c;
    }
    a.end_standstill();
    t += 120.0;  // driving to the next stop
    return last;
  };
  EXPECT_FALSE(stand(0.5));
  EXPECT_FALSE(stand(0.5));
  EXPECT_TRUE(a.tilted());
  EXPECT_FALSE(a.observable()) << "one tilt cannot tell";
  EXPECT_EQ(a.value(), 0.0);
  EXPECT_TRUE(stand(-2.5));
  EXPECT_TRUE(a.observable());
  // Noise-free blocks: only the prior's pull is left (the posterior mean keeps e·σ²/σ₀² of it).
  const double sigma = a.tilted_fit().axial_sigma();
  EXPECT_LT(sigma, 0.5 * o.acc_bias_spread);
  EXPECT_NEAR(a.value(), e * (1.0 - sigma * sigma / (o.acc_bias_spread * o.acc_bias_spread)), 0.2 * sigma);
  EXPECT_GT(a.seconds(), 100.0);
  EXPECT_LT(a.reference_seconds(), a.seconds()) << "a tilt's lever is worth less than standing seconds";
  EXPECT_FALSE(a.held());

  // next_start: the same standstills give the same estimate, held, and nothing applied.
  o.axial_acc_tilted = TiltedAxialAcc::next_start;
  AxialAccelerometer h(o);
  t = 0.0;
  for (const double alpha_deg : {0.5, 0.5, -2.5}) {
    const double alpha = alpha_deg * deg_to_rad;
    for (int k = 0; k < 100; ++k, t += 0.6) {
      const Eigen::Vector3d f(gamma * std::cos(alpha) * (1.0 + 7e-4) / (1.0 + 5e-4), 0.0, gamma * std::sin(alpha) + e);
      EXPECT_FALSE(h.add(f, 0.6, false, t, 5e-4)) << "no change in this run";
    }
    h.end_standstill();
    t += 120.0;
  }
  EXPECT_TRUE(h.observable());
  EXPECT_EQ(h.value(), 0.0);
  ASSERT_TRUE(h.held());
  EXPECT_NEAR(*h.held(), a.value(), 1e-12);
  // off: the tilted fit does not run.
  o.axial_acc_tilted = TiltedAxialAcc::off;
  AxialAccelerometer n(o);
  for (int k = 0; k < 300; ++k) EXPECT_FALSE(n.add({gamma, 0.0, e}, 0.6, false, 0.6 * k, 0.0));
  EXPECT_FALSE(n.observable());
  EXPECT_FALSE(n.held());
}

}  // namespace
}  // namespace rimu::test
