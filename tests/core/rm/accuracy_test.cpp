// The accuracy the engine reaches with MTi-1 white noise on the closed-form rotation:
// ε(300 s) of the x/y gyros against the white-noise floor N_g·√T (METHOD.md, Eq. 3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/units.hpp"
#include "synth.hpp"

namespace rimu::test {
namespace {

struct Eps {
  double gx = 0, gy = 0, gz = 0, ax = 0, ay = 0;
};

// Mean output error over the T seconds after RM became active, × T (ε = Δω·T).
Eps run_eps(Synth s, RmOptions o, double T) {
  o.sampling = s.mean_samples ? Sampling::mean : Sampling::point;  // what the generator's samples are
  Collect c;
  RmEngine eng(o, c);
  s.run(eng, s.t_lock + 10.0 + T + 3.0);
  double t0 = -1;
  Eigen::Vector3d dth = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
  double span = 0.0;
  for (const Output& x : c.out) {
    if (!x.rm) continue;
    if (t0 < 0) t0 = to_seconds(x.t_ns);
    if (to_seconds(x.t_ns) > t0 + T) break;
    dth += x.dth - s.w_body * x.dt;
    dv += x.dv - s.f_body * x.dt - Eigen::Vector3d(0, 0, s.acc_z_bias) * x.dt;
    span += x.dt;
  }
  Eps e;
  const double k = T / span;  // normalise to exactly T
  e.gx = dth.x() * k;
  e.gy = dth.y() * k;
  e.gz = (dth.z() + s.w_body.z() * span) * k;  // the Earth/body axial rate is in the bias (no latitude)
  e.ax = dv.x() / span;
  e.ay = dv.y() / span;
  return e;
}

Synth mti1(unsigned seed, double hz) {
  Synth s;
  s.seed = seed;
  s.rate_hz = hz;
  s.t_lock = 10.0;
  s.f_body = {9.81, 0.0, 0.0};  // horizontal axis: the hard case for the accelerometers
  s.gyr_noise = 0.007 * kDeg;   // 0.007 °/s/√Hz
  s.acc_noise = 120e-6 * 9.81;  // 120 µg/√Hz
  s.ripple = 0.02;
  s.tilt = {0.0044, 0.0};       // 0.25°
  s.lever = {0.004, 0.0};
  s.magnet_offset = {0, 0.5 * kDeg, -0.3 * kDeg, 0.2 * kDeg};
  s.gyr_z_scale = 0.001;
  s.gyr_bias = {0.18 * kDeg, -0.05 * kDeg};
  s.mean_samples = true;  // as the MTi-1 reports Acceleration / RateOfTurn (interval means)
  return s;
}

TEST(Accuracy, IncrementNearTheWhiteNoiseFloor) {
  const double T = 300.0;
  const double floor = 0.007 * kDeg * std::sqrt(T);  // ≈ 0.12°
  for (double hz : {100.0, 40.0}) {
    for (int points : {4, 1}) {
      RmOptions o;
      o.points = points;
      double ss = 0.0, az = 0.0, amax = 0.0;
      const int seeds = 6;
      for (int k = 1; k <= seeds; ++k) {
        const Eps e = run_eps(mti1(static_cast<unsigned>(k), hz), o, T);
        ss += e.gx * e.gx + e.gy * e.gy;
        az += e.gz * e.gz;
        amax = std::max(amax, std::hypot(e.ax, e.ay));
      }
      const double rms = std::sqrt(ss / (2 * seeds));
      const double rms_z = std::sqrt(az / seeds);
      std::printf("[ measure  ] %3.0f Hz P=%d: eps_xy RMS %.3f deg = %.2f x floor, eps_z RMS %.3f deg, "
                  "max |acc err| %.3f mg\n",
                  hz, points, rms / kDeg, rms / floor, rms_z / kDeg, amax * m_s2_to_mg);
      // Target 1.5× (P=4) with tilt × ripple coupling: measured ~1.7× (see docs); 3× for P=1.
      EXPECT_LT(rms, (points == 4 ? 2.0 : 3.0) * floor);
      EXPECT_LT(amax, 0.5e-3 * 9.81);
      // Static Z error would be the 0.12 °/s bias × 300 s ≈ 36°; calibrated: far below.
      // The window starts at the first RM output, inside the 8-revolution scale window:
      // measured 0.67–0.82° with provisional scales, 2.4° without them.
      EXPECT_LT(rms_z, 1.5 * kDeg);
    }
  }
}

}  // namespace
}  // namespace rimu::test
