#pragma once
// The variance of each published increment per axis (INTERFACES.md "Further contract":
// `dth_var`, `dv_var`; docs/consumers.md "Variances"): the white noise over the interval
// plus what the error of the bias estimate adds,
//
//   var(dθ_i) = N_g² · s  +  dt² · g(Δψ) · var(b̂_i − b_i(t)),
//
// s the interval's white-noise exposure (Σ of the squared integration weights × the
// sample rate: dt for an integral over many samples, dt²·f_s for one sample held over dt),
// Δψ the angle the platform turned over it (an in-plane bias error in S turns with the
// platform, so over a part of a revolution it partly cancels: |∫R(ψ)dt|²/dt² =
// 2(1 − cos Δψ)/Δψ², 1 for a short or non-turning interval, 0 over a whole turn).
//
// The bias b(t) = constant + a first-order Gauss–Markov process (σ, τc) as rimu-sim models
// it (σ = bias instability / 0.6174, core/sim/gauss_markov.hpp). An estimate that is the
// mean over a window [e − T, e] of the measured rate errs by
//
//   var(b̂ − b(t)) = N²/T  +  σ² · (1 + V(T) − 2·C(t; e − T, e)),
//
// N²/T the white noise averaged over the window, V = 2(x − 1 + e^−x)/x² (x = T/τc) the
// variance of the process's window mean over σ², C its covariance with b(t) over σ².
// The constant part is what the estimate takes out. No estimate (nothing learned yet, the
// axial accelerometer before a standstill against normal gravity, since rotation does not
// modulate it): the prior, the turn-on spread and the process together, spread² + σ². `paper` and `continuous` add what their own
// approximations make on a moving vehicle, measured (ModeErrorEstimate, the exposure's
// extras). Pure arithmetic: the engine says what each estimate is (BiasReference) and
// what each interval is (IncrementExposure).
#include <Eigen/Core>

#include "core/output.hpp"

namespace rimu {

/// A Gauss–Markov process's Allan-deviation peak over its σ: the datasheet's bias
/// instability B is that peak, σ = B / 0.6174 (as rimu-sim models it).
inline constexpr double gm_adev_peak_over_sigma = 0.6173643;

/// One sensor triad's error model (config `sensor.gyro` / `sensor.acc`).
struct TriadErrorModel {
  double noise_density = 0.0;     ///< N [unit/s/√Hz … unit/√Hz]
  double bias_instability = 0.0;  ///< ADEV floor B of the Gauss–Markov process [unit]
  double corr_time_s = 1.0;       ///< its correlation time τc [s]
  double spread = 0.0;            ///< 1σ of the turn-on bias across sensors (the prior) [unit]
  /// The process's σ from B (its Allan-deviation peak is 0.6174·σ).
  double gm_sigma() const;
};

/// What a bias estimate is: the mean over [end_t − window_s, end_t] (valid), or none.
struct BiasReference {
  bool valid = false;
  double window_s = 0.0;
  double end_t = 0.0;
  /// The variance of a constant the estimate took in with the bias and cannot tell from
  /// it [unit²] (the axial gyro: the Earth's rate along the axis, unless the site says it).
  double absorbed_var = 0.0;
  /// ≥ 0: the estimate is a filter that tracks the Gauss–Markov part (AxialZupt), and this is
  /// its error variance at end_t [unit²]; after it the error grows by σ²(1 − e^(−2Δt/τc)).
  double tracked_var = -1.0;
};

/// The interval of one output, as the integrator formed it.
struct IncrementExposure {
  double white_s = 0.0;  ///< Σ w_i² · f_s [s]: the white-noise variance is N² · white_s
  double turn = 0.0;     ///< platform angle turned over the interval [rad] (0: held)
  /// The axial gyro's white-noise exposure when it differs (< 0: white_s): `continuous`
  /// with the gyro phase (standing, no rate profile yet) takes the platform's rate from the
  /// last segment's gyro angle, so the axial output is that segment's mean body rate,
  /// dt²/T_seg.
  double axial_white_s = -1.0;
  /// Further variances per axis the output's method adds [(m/s)², rad²]: what `paper` and
  /// `continuous` leave out by their approximations (ModeErrorEstimate), and `paper`'s
  /// axial gyro: the platform rate's departure from the revolution's mean that Eq. 14
  /// assumes away.
  Eigen::Vector3d dv_extra = Eigen::Vector3d::Zero();
  Eigen::Vector3d dth_extra = Eigen::Vector3d::Zero();
};

class IncrementVariance {
 public:
  IncrementVariance(const TriadErrorModel& gyro, const TriadErrorModel& acc) : gyro_(gyro), acc_(acc) {}

  /// Sets out.dth_var, out.dv_var (and has_var) for the output `out` over (t − dt, t] (t in
  /// the references' seconds, the engine's):
  /// in-plane (x, y) with the estimate `in_plane` (the gyros' and accelerometers' share one
  /// window), the axial gyro with `axial`, the axial accelerometer with `axial_acc` (its
  /// standstill estimate against normal gravity; none: the prior).
  void apply(Output& out, double t, const IncrementExposure& x, const BiasReference& in_plane, const BiasReference& axial,
             const BiasReference& axial_acc = {}) const;

  /// var(b̂ − b(t)) of one axis for an estimate `ref` (the prior when none).
  static double bias_error_var(const TriadErrorModel& m, const BiasReference& ref, double t);
  /// 2(1 − cos Δψ)/Δψ²: the share of an in-plane bias error left after the platform
  /// turned by Δψ.
  static double turn_factor(double turn);

 private:
  TriadErrorModel gyro_, acc_;
};

}  // namespace rimu
