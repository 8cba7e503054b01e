#pragma once
// Scoring one run against a truth (rimuctl eval, INTERFACES.md): the run's output
// increments over a window [a, b] minus the truth's integral over the very same intervals,
//   Δω = (Σ dth − ∫ω_true dt) / τ,   Δa = (Σ dv − ∫f_true dt) / τ   (τ = Σ dt),
// then Eq. (3) at T. Each output is compared over its own [t − dt, t], so a moving body
// is scored against what it did in the spans the run covered (METHOD.md "On a moving
// vehicle"). Reading the files is the caller's; this is the arithmetic.
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "core/eval/error_growth.hpp"
#include "core/eval/standstill_score.hpp"

namespace rimu::eval {

/// One output of a run (an `imu` message): the increments over (t − dt, t].
struct RunOutput {
  double t = 0, dt = 0;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dth = Eigen::Vector3d::Zero();
  bool rm = false;  ///< rotation-compensated
  bool has_var = false;  ///< dth_var, dv_var given
  Eigen::Vector3d dth_var = Eigen::Vector3d::Zero(), dv_var = Eigen::Vector3d::Zero();
};

/// The axial calibration's revolution window (the `axial_calibrated` event's "window").
struct AxialWindow {
  double t0 = 0, t1 = 0;
};

/// A later standstill refresh of the axial bias (`axial_bias_updated`): measured over
/// [t − standing_s, t].
struct AxialRefresh {
  double t = 0, standing_s = 0;
};

/// What a run says besides its increments.
struct RunEvents {
  std::optional<AxialWindow> axial;
  std::vector<AxialRefresh> refreshes;
  MotionTimeline vehicle;  ///< the vehicle-dynamics detector's decisions
  bool has_vehicle = false;
};

/// The truth a run is compared with (rimu-sim --truth): body-frame ω and f, and when the
/// simulator states them the realised white noise (nw, nf) and gyro bias instability (nb)
/// as running integrals.
struct Truth {
  CumulativeIntegral w, f, nw, nf, nb;
  MotionTimeline vehicle;  ///< the truth's "standing" per sample, held until the next
  bool has_noise = false, has_drift = false, has_standing = false;
  std::optional<double> first_moving;  ///< the first sample that does not stand
  double t_first = std::numeric_limits<double>::quiet_NaN();  ///< of the first and last sample
  double t_last = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> gyro_noise, acc_noise;  ///< densities the truth's header states
};

/// Where the truth's ω and f come from: a Truth, or (truth == nullptr) a body at rest with
/// ω = 0 and a constant specific force (the paper's initial alignment).
struct TruthSource {
  const Truth* truth = nullptr;
  Eigen::Vector3d static_f = Eigen::Vector3d::Zero();
  Eigen::Vector3d w(double a, double b) const;  ///< ∫ω over [a, b]
  Eigen::Vector3d f(double a, double b) const;  ///< ∫f over [a, b]
};

/// ε, ΔV, ΔS of the window so far, at τ = `tau` seconds since its start.
struct CurvePoint {
  double tau = 0;
  Eigen::Vector3d eps = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero(), ds = Eigen::Vector3d::Zero();
};

/// The errors of one run over its window.
struct RunResult {
  double a = 0, b = 0;  ///< the interval the window's outputs span
  std::size_t outputs = 0;
  double covered = 0;  ///< Σ dt of the window's outputs (b − a when they are contiguous)
  Eigen::Vector3d dw = Eigen::Vector3d::Zero(), da = Eigen::Vector3d::Zero();  ///< mean errors
  ErrorGrowth at_T;
  std::optional<ErrorGrowth> noise;          ///< the realised white noise's share
  std::optional<Eigen::Vector3d> drift_eps;  ///< the realised gyro bias instability's share of ε
  std::vector<CurvePoint> curve;             ///< after each output of the window
  std::optional<AxialWindow> z_ref;          ///< where the axial drift is measured from
};

/// The paper's initial alignment: the mean output specific force Σdv / Σdt over the first
/// `seconds` of the run (zero for an empty run).
Eigen::Vector3d alignment_f(const std::vector<RunOutput>& run, double seconds = 10.0);

/// The window start (device time): `from` seconds after the run's first output interval
/// starts, or by default 20 s after the first rotation-compensated output starts (the
/// stream start when the run never rotates). The run must not be empty.
double window_start(const std::vector<RunOutput>& run, const std::optional<double>& from);

/// Scores the outputs that start at or after `start`, until they span T seconds. With
/// `noise_truth` (its noise / drift integrals) also the realised noise's and drift's shares;
/// the drift is taken since the start-up calibration: the stream's start to the first
/// compensated output for X/Y, and for Z the axial calibration's window or the last axial
/// bias refresh before the window, when `events` states them.
RunResult evaluate(const std::vector<RunOutput>& run, const TruthSource& src, double start, double T,
                   const Truth* noise_truth, const RunEvents* events = nullptr);

/// The in-plane accelerometer error [mg]: the RMS over X and Y of the window's mean errors
/// Δa (the "in-plane acc err" of docs/results.md, which takes the RMS of the per-axis
/// acc_err_mg over seeds and both axes).
double acc_inplane_mg(const RunResult& r);
/// The larger of |Δa_x|, |Δa_y| [mg] (docs/results.md's "worst").
double acc_inplane_worst_mg(const RunResult& r);

}  // namespace rimu::eval
