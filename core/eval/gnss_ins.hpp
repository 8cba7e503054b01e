#pragma once
// A loosely coupled GNSS/INS filter: the aided navigation yardstick's (rimuctl eval --nav
// --aided), shaped like the one a user runs on rimu's output (KF-GINS: a 21-state error-state
// EKF). It judges an input as an aided filter uses it: what the filter cannot calibrate out
// while GNSS is there shows in the drift of an outage after it.
//
// Nominal state: the strapdown mechanisation (core/eval/strapdown, ENU) driven by the input's
// increments compensated with the estimated sensor errors,
//   dθ' = (dθ − b_g·dt) ⊘ (1 + s_g),   dv' = (dv − b_a·dt) ⊘ (1 + s_a)   (per axis).
// Error state x (21): δr (ENU, m), δv (ENU), φ, δb_g, δb_a, δs_g, δs_a, where δr, δv are
// estimate − truth, the attitude error φ is Ĉ = (I − [φ×])·C (C = C_B^L), and the sensor-error
// states are truth − estimate (then δω = δb_g + diag(ω)·δs_g, δf = δb_a + diag(f)·δs_a):
//   δṙ = δv
//   δv̇ = [f^L×]·φ + C·δf − [(2ω_ie + ω_el)×]·δv + C·w_a
//   φ̇  = −[ω_iL×]·φ − C·δω − C·w_g
//   each sensor error: first-order Gauss–Markov, ẋ = −x/T + w, q = 2σ²/T.
// (Left out: the Earth and transport rate's dependence on δr and δv, and gravity's on the
// height, δg = −2g/R·δh; both are tiny over a two-minute outage: 2g/R ≈ 3e-6 s⁻².)
// Measurement: the GNSS position, z = r̂ − r_GNSS in ENU metres, the antenna at the IMU.
// Propagation: Φ ≈ I + F·Δt + (F·Δt)²/2 over ≥ 10 ms of gathered increments, Q by the
// trapezoid; the update in Joseph form; after each update the error state goes into the
// nominal state and the sensor-error estimates (an error-state reset, P unchanged).
#include <Eigen/Core>

#include "core/eval/strapdown.hpp"
#include "core/units.hpp"

namespace rimu::eval {

/// The filter's noise model. Defaults: the MTi-1's white noise (0.007 °/s/√Hz, 120 µg/√Hz),
/// turn-on biases up to a few σ of rimu-sim's randomized draws (0.2 °/s, 5 mg), datasheet
/// bias instability (10 °/h, 0.03 mg rounded up to 0.1 mg), KF-GINS's scale-factor σ
/// (1000 ppm) and correlation time (1 h), an RTK-like GNSS (2 cm horizontal, 5 cm vertical).
struct GnssInsTuning {
  Eigen::Vector3d gyro_noise = Eigen::Vector3d::Constant(0.007 * deg_to_rad);  ///< [rad/s/√Hz]
  Eigen::Vector3d acc_noise = Eigen::Vector3d::Constant(120.0 * micro_g);   ///< [m/s²/√Hz]
  double gyro_bias_initial = 0.2 * deg_to_rad;             ///< σ at the start [rad/s]
  double gyro_bias_instability = 10.0 / rad_s_to_deg_h;     ///< Gauss–Markov σ [rad/s]
  double acc_bias_initial = 5000.0 * micro_g;              ///< [m/s²]
  double acc_bias_instability = 100.0 * micro_g;           ///< [m/s²]
  double scale_initial = 1e-3, scale_instability = 1e-3;  ///< gyro and accelerometer [1]
  double corr_time_s = 3600.0;
  double init_pos = 0.02, init_vel = 0.01;          ///< σ of the start state [m], [m/s]
  double init_att = 0.01 * deg_to_rad;               ///< [rad]
  double gnss_horizontal = 0.02, gnss_vertical = 0.05;  ///< GNSS position σ [m]
};

class GnssInsFilter {
 public:
  static constexpr int n = 21;
  using Matrix = Eigen::Matrix<double, n, n>;

  GnssInsFilter(const NavState& start, const NavEarth& earth, const GnssInsTuning& tuning);

  /// One increment over dt (> 0; others are ignored): compensated and mechanised; the
  /// covariance is propagated once ≥ 10 ms have gathered (at the gathered mean rates).
  void predict(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt);
  /// The same without the covariance: an outage, where no update follows.
  void coast(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt);
  /// A GNSS position (φ [rad], λ [rad], h [m]) at the current time: update and reset.
  void update_position(const Eigen::Vector3d& gnss_pos);

  const NavState& state() const { return nav_.state(); }
  const Eigen::Vector3d& gyro_bias() const { return bg_; }  ///< [rad/s]
  const Eigen::Vector3d& acc_bias() const { return ba_; }   ///< [m/s²]
  const Eigen::Vector3d& gyro_scale() const { return sg_; }
  const Eigen::Vector3d& acc_scale() const { return sa_; }
  const Matrix& covariance() const { return p_; }

 private:
  Strapdown nav_;
  GnssInsTuning tuning_;
  Eigen::Vector3d bg_ = Eigen::Vector3d::Zero(), ba_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sg_ = Eigen::Vector3d::Zero(), sa_ = Eigen::Vector3d::Zero();
  Matrix p_ = Matrix::Zero();
  // Increments gathered since the covariance was last propagated.
  double pending_dt_ = 0.0;
  Eigen::Vector3d pending_th_ = Eigen::Vector3d::Zero(), pending_v_ = Eigen::Vector3d::Zero();

  /// Compensates one increment with the estimated sensor errors.
  void compensate(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt, Eigen::Vector3d& th,
                  Eigen::Vector3d& vv) const;
  void propagate_covariance();
};

}  // namespace rimu::eval
