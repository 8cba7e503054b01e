#pragma once
// Sample correction, body-frame rotation and exact integration over sub-sample intervals
// (METHOD.md "Output modes", items 1, 5, 6).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/output.hpp"
#include "core/rm/bias_estimator.hpp"
#include "core/rm/sample_buffer.hpp"

namespace rimu {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Everything applied to a raw sample before rotation: the latest bias solution and
/// coupling (x/y) and the axial calibration (z).
struct Correction {
  BiasSolution sol;  ///< with its coupling set; sol.valid false: no x/y correction yet
  double axial_bias = 0.0;   ///< [rad/s]
  double axial_scale = 0.0;  ///< relative
  /// The rotation axis n in the sensor frame. A mount tilt puts n off z: the gyros show it
  /// as their rate coupling (x/y += n_xy·ω_z), so n ≈ normalize(gyr_c, 1).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Mean axial specific force over the bias window. Along a tilted axis the force n·f is
  /// constant in S and puts n_xy·(n·f) into the in-plane accelerometers: the bias fit takes
  /// it for a sensor bias, so it is given back here.
  double axis_force = 0.0;

  /// Sets the axis from the gyro coupling and the window's mean axial force.
  void set_axis(const Eigen::Vector2d& gyr_coupling, double mean_axial_force) {
    axis = Eigen::Vector3d(gyr_coupling.x(), gyr_coupling.y(), 1.0).normalized();
    axis_force = mean_axial_force;
  }

  /// Corrected sensor-frame specific force and rate. w is the sample's axial rate
  /// (ω_z − axial bias) that the coupling regressors use.
  void apply(const BufferedSample& s, Eigen::Vector3d& acc, Eigen::Vector3d& gyr) const;
};

/// Rz(θ)·v for the x/y part (C_S^B of Eq. 5); z unchanged.
inline Eigen::Vector3d rotate_z(double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

/// Rotation by θ about the unit axis n (Rodrigues): C_S^B(θ) when the platform turns S
/// about n (Eq. 5 when n = z).
inline Eigen::Vector3d rotate_axis(double theta, const Eigen::Vector3d& n, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return c * v + s * n.cross(v) + (1.0 - c) * n.dot(v) * n;
}

/// Body-frame integrand of one sample at phase θ: [f_B (3), ω_B x, ω_B y, ω_z'] where
/// ω_z' is the corrected axial rate (the platform's turn is removed per segment, item 6).
/// The specific force turns about the estimated axis: with a mount tilt τ, turning about z
/// instead would leave g·τ in the in-plane output (4.4 mg for 0.25° with a vertical axis).
/// The rates turn about z: their coupling is already removed, and what stays is small.
inline Vector6d body_integrand(const Correction& k, const BufferedSample& s, double theta) {
  Eigen::Vector3d acc, gyr;
  k.apply(s, acc, gyr);
  Vector6d f;
  f.head<3>() = rotate_axis(theta, k.axis, acc);
  f.tail<3>() = rotate_z(theta, gyr);
  return f;
}

/// ∫_{u0}^{u1} F dt over the buffered samples with the trapezoid rule, the partial
/// sample intervals at both ends interpolated linearly — in the body frame, where the
/// signal is slow (interpolating the rotating sensor-frame signal would not be exact).
/// F(i) gives the integrand at buffer index i. u0, u1 are clamped to the buffer.
template <class F>
Vector6d integrate(const SampleBuffer& buf, double u0, double u1, F&& f) {
  Vector6d sum = Vector6d::Zero();
  if (buf.size() < 2) return sum;
  u0 = std::max(u0, buf.front().t);
  u1 = std::min(u1, buf.back().t);
  if (!(u1 > u0)) return sum;
  auto value_at = [&](double u, std::size_t j) -> Vector6d {  // j: first index with t > u (≥ 1)
    if (j >= buf.size()) return f(buf.size() - 1);
    const double ta = buf[j - 1].t, tb = buf[j].t;
    const double w = (u - ta) / (tb - ta);
    return (1.0 - w) * f(j - 1) + w * f(j);
  };
  const std::size_t i0 = buf.upper_index(u0);  // first sample strictly inside
  const std::size_t i1 = buf.upper_index(u1);  // first sample after u1
  double t_prev = u0;
  Vector6d f_prev = value_at(u0, i0);
  for (std::size_t i = i0; i < i1; ++i) {
    const Vector6d fi = f(i);
    sum += 0.5 * (buf[i].t - t_prev) * (f_prev + fi);
    t_prev = buf[i].t;
    f_prev = fi;
  }
  if (u1 > t_prev) {
    const Vector6d f1 = value_at(u1, i1);
    sum += 0.5 * (u1 - t_prev) * (f_prev + f1);
  }
  return sum;
}

/// Output record from an integral over [t1 − dt, t1]; `axial_turn` (the known platform
/// angle over it) is subtracted from the axial increment.
Output make_output(double t1, double dt, const Vector6d& integral, double axial_turn, RmMode mode,
                   bool rm, std::uint64_t rev, int cp);

}  // namespace rimu
