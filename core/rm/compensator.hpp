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

/// Everything applied to a raw sample before rotation: the in-plane bias and rate
/// coupling (x/y) and their common scale, the axial calibration and the axial
/// accelerometer's error and tilt (z).
///
/// The body frame is the platform frame: its z axis is the rotation axis
/// (docs/method-implementation.md, "Frames"). A sensor tilted on the platform sees the
/// axial specific force n·f along its own tilted axis, constant in S like a bias, so the
/// bias fit removes it and the corrected force turns about z (Eq. 5): no tilt estimate
/// touches the accelerometers. The tilt (and the gyros' own misalignment) couples the
/// platform rate into the in-plane gyros; that coupling is removed per sample.
struct Correction {
  bool valid = false;  ///< false: no x/y correction yet
  /// x/y correction at axial rate w:  gyro −= gyr_b0 + gyr_c·w,  accel −= acc_b0 + acc_c·w².
  Eigen::Vector2d gyr_b0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d gyr_c = Eigen::Vector2d::Zero();
  Eigen::Vector2d acc_b0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d acc_c = Eigen::Vector2d::Zero();
  double axial_bias = 0.0;   ///< [rad/s]
  double axial_scale = 0.0;  ///< relative
  double axial_acc = 0.0;    ///< [m/s²] the axial accelerometer's error (AxialAccelerometer)
  double in_plane_scale = 0.0;  ///< the in-plane accelerometers' common scale error (InPlaneScale)
  /// The raw axial force over the bias windows: the in-plane accelerometers of a sensor
  /// tilted by c read c·f_z, and acc_b0 holds c·acc_axial_ref of it [m/s²].
  double acc_axial_ref = 0.0;
  /// The in-plane gyros' unmodulated g-sensitivity (GyroGSensitivity): gyro −= gyr_g·accel
  /// [rad/s per m/s²], the corrected in-plane force of the same sample.
  Eigen::Matrix2d gyr_g = Eigen::Matrix2d::Zero();

  Eigen::Vector2d gyr_correction(double w) const { return gyr_b0 + gyr_c * w; }
  Eigen::Vector2d acc_correction(double w) const { return acc_b0 + acc_c * (w * w); }

  /// Corrected sensor-frame specific force and rate. The sample's axial rate
  /// s.rate (ω_z − axial bias) is what the coupling regressors use.
  void apply(const BufferedSample& s, Eigen::Vector3d& acc, Eigen::Vector3d& gyr) const;
};

/// Rz(θ)·v for the x/y part (C_S^B of Eq. 5); z unchanged.
inline Eigen::Vector3d rotate_z(double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

/// Body-frame integrand of one sample at phase θ: [f_B (3), ω_B x, ω_B y, ω_z'] where
/// ω_z' is the corrected axial rate (the platform's turn is removed per segment, item 6).
inline Vector6d body_integrand(const Correction& k, const BufferedSample& s, double theta) {
  Eigen::Vector3d acc, gyr;
  k.apply(s, acc, gyr);
  Vector6d f;
  f.head<3>() = rotate_z(theta, acc);
  f.tail<3>() = rotate_z(theta, gyr);
  return f;
}

/// ∫_{u0}^{u1} F dt over the buffered samples with the trapezoid rule, the partial
/// sample intervals at both ends interpolated linearly — in the body frame, where the
/// signal is slow (interpolating the rotating sensor-frame signal would not be exact).
/// F(i) gives the integrand at buffer index i. u0, u1 are clamped to the buffer (u1 to the
/// last sample's stamp: a mean sample holds its value to the end of its interval).
template <class F>
Vector6d integrate(const SampleBuffer& buf, double u0, double u1, F&& f) {
  Vector6d sum = Vector6d::Zero();
  if (buf.size() < 2) return sum;
  u0 = std::max(u0, buf.front().t);
  u1 = std::min(u1, buf.back().stamp);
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

/// Output record from an integral over an interval of dt (its end time travels beside it,
/// OutputIntegrator::Emit); `axial_turn` (the known platform angle over it) is subtracted
/// from the axial increment.
Output make_output(double dt, const Vector6d& integral, double axial_turn, RmMode mode,
                   bool rm, std::uint64_t rev, int cp);

}  // namespace rimu
