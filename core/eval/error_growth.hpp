#pragma once
// The paper's error yardstick (Eq. 3) and the pieces an evaluator needs to apply it to a
// run: cumulative integrals of a sampled truth, and the white-noise floor.
#include <Eigen/Core>
#include <vector>

namespace rimu::eval {

inline constexpr double g_eq3 = 9.81;  ///< g of Eq. 3 [m/s^2]

/// Eq. 3 at time T for one set of mean errors (per axis).
struct ErrorGrowth {
  Eigen::Vector3d eps = Eigen::Vector3d::Zero();  ///< attitude error ε = Δω·T [rad]
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();   ///< ΔV = Δa·T + Δω·g·T²/2 [m/s]
  Eigen::Vector3d ds = Eigen::Vector3d::Zero();   ///< ΔS = Δa·T²/2 + Δω·g·T³/6 [m]
};

/// Eq. 3: mean gyro error dw [rad/s] and mean accelerometer error da [m/s^2] over T [s].
ErrorGrowth error_growth(const Eigen::Vector3d& dw, const Eigen::Vector3d& da, double T);

/// The white-noise floor of Eq. 3 at T: the mean of white noise over T has the standard
/// deviation N/√T, so ε_floor = N_g·√T, ΔV_floor = N_a·√T + ε_floor·g·T/2,
/// ΔS_floor = N_a·√T·T/2 + ε_floor·g·T²/6. N in SI (rad/s/√Hz, m/s²/√Hz).
struct NoiseFloor {
  double eps = 0.0, dv = 0.0, ds = 0.0;
};
NoiseFloor noise_floor(double gyro_noise_density, double acc_noise_density, double T);

/// A vector quantity integrated over time, built from samples (t_i, x_i) with the
/// trapezoid rule; integral(a, b) interpolates linearly inside the sample grid and holds
/// the end values outside it.
class CumulativeIntegral {
 public:
  void add(double t, const Eigen::Vector3d& x);
  /// Adds a sample whose running integral is already known (e.g. a simulator's realised
  /// noise integral): stored as is, not integrated again.
  void add_integrated(double t, const Eigen::Vector3d& integral);
  Eigen::Vector3d at(double t) const;  ///< ∫ from the first sample to t
  Eigen::Vector3d integral(double a, double b) const { return at(b) - at(a); }
  bool empty() const { return t_.empty(); }
  double front_time() const { return t_.front(); }
  double back_time() const { return t_.back(); }

 private:
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> cum_;
  Eigen::Vector3d last_x_ = Eigen::Vector3d::Zero();
};

}  // namespace rimu::eval
