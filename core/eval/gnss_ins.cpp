#include "core/eval/gnss_ins.hpp"

#include <cmath>

#include "core/earth_model.hpp"

namespace rimu::eval {
namespace {

// The error state's blocks.
constexpr int ir = 0, iv = 3, ia = 6, ibg = 9, iba = 12, isg = 15, isa = 18;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

GnssInsFilter::GnssInsFilter(const NavState& start, const NavEarth& earth, const GnssInsTuning& tuning)
    : nav_(start, earth), tuning_(tuning) {
  auto set = [&](int at, double sigma) { p_.block<3, 3>(at, at) = Eigen::Matrix3d::Identity() * sigma * sigma; };
  set(ir, tuning.init_pos);
  set(iv, tuning.init_vel);
  set(ia, tuning.init_att);
  set(ibg, tuning.gyro_bias_initial);
  set(iba, tuning.acc_bias_initial);
  set(isg, tuning.scale_initial);
  set(isa, tuning.scale_initial);
}

void GnssInsFilter::compensate(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt,
                               Eigen::Vector3d& th, Eigen::Vector3d& vv) const {
  th = (dth - bg_ * dt).cwiseQuotient(Eigen::Vector3d::Ones() + sg_);
  vv = (dv - ba_ * dt).cwiseQuotient(Eigen::Vector3d::Ones() + sa_);
}

void GnssInsFilter::coast(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt) {
  if (!(dt > 0.0)) return;
  Eigen::Vector3d th, vv;
  compensate(dth, dv, dt, th, vv);
  nav_.update(th, vv, dt);
}

void GnssInsFilter::predict(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt) {
  if (!(dt > 0.0)) return;
  Eigen::Vector3d th, vv;
  compensate(dth, dv, dt, th, vv);
  nav_.update(th, vv, dt);
  pending_dt_ += dt;
  pending_th_ += th;
  pending_v_ += vv;
  if (pending_dt_ >= 0.01) propagate_covariance();
}

void GnssInsFilter::propagate_covariance() {
  const double dt = pending_dt_;
  if (!(dt > 0.0)) return;
  // The Jacobian at the current attitude and the gathered increments' mean rates.
  const NavState& s = nav_.state();
  const Eigen::Matrix3d c = s.att.toRotationMatrix();
  const Eigen::Vector3d w_b = pending_th_ / dt, f_b = pending_v_ / dt;
  pending_dt_ = 0.0;
  pending_th_.setZero();
  pending_v_.setZero();
  const double lat = s.pos.x(), h = s.pos.z();
  const Eigen::Vector3d w_ie = Eigen::Vector3d(0.0, std::cos(lat), std::sin(lat)) * nav_.earth().omega;
  const Eigen::Vector3d w_el = earth::transport_rate(lat, h, s.vel);

  Matrix f = Matrix::Zero();
  f.block<3, 3>(ir, iv) = Eigen::Matrix3d::Identity();
  f.block<3, 3>(iv, iv) = -skew(2.0 * w_ie + w_el);
  f.block<3, 3>(iv, ia) = skew(c * f_b);
  f.block<3, 3>(iv, iba) = c;
  f.block<3, 3>(iv, isa) = c * f_b.asDiagonal();
  f.block<3, 3>(ia, ia) = -skew(w_ie + w_el);
  f.block<3, 3>(ia, ibg) = -c;
  f.block<3, 3>(ia, isg) = -c * w_b.asDiagonal();
  const double k = 1.0 / tuning_.corr_time_s;
  for (int i = ibg; i < n; ++i) f(i, i) = -k;

  // Φ ≈ I + F·dt + (F·dt)²/2; Q_d ≈ (Φ·Q·Φᵀ + Q)·dt/2 (trapezoid).
  const Matrix fdt = f * dt;
  const Matrix phi = Matrix::Identity() + fdt + 0.5 * fdt * fdt;
  Matrix q = Matrix::Zero();
  q.block<3, 3>(iv, iv) = c * tuning_.acc_noise.cwiseAbs2().asDiagonal() * c.transpose();
  q.block<3, 3>(ia, ia) = c * tuning_.gyro_noise.cwiseAbs2().asDiagonal() * c.transpose();
  auto gm = [&](int at, double sigma) { q.block<3, 3>(at, at) = Eigen::Matrix3d::Identity() * 2.0 * sigma * sigma * k; };
  gm(ibg, tuning_.gyro_bias_instability);
  gm(iba, tuning_.acc_bias_instability);
  gm(isg, tuning_.scale_instability);
  gm(isa, tuning_.scale_instability);
  p_ = phi * p_ * phi.transpose() + 0.5 * (phi * q * phi.transpose() + q) * dt;
}

void GnssInsFilter::update_position(const Eigen::Vector3d& gnss_pos) {
  propagate_covariance();
  NavState s = nav_.state();
  const Eigen::Vector3d z = earth::level_offset(s.pos, gnss_pos);
  Eigen::Matrix<double, 3, n> hm = Eigen::Matrix<double, 3, n>::Zero();
  hm.block<3, 3>(0, ir) = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r(tuning_.gnss_horizontal * tuning_.gnss_horizontal,
                          tuning_.gnss_horizontal * tuning_.gnss_horizontal,
                          tuning_.gnss_vertical * tuning_.gnss_vertical);
  const Eigen::Matrix3d sm = hm * p_ * hm.transpose() + Eigen::Matrix3d(r.asDiagonal());
  const Eigen::Matrix<double, n, 3> gain = p_ * hm.transpose() * sm.inverse();
  const Eigen::Matrix<double, n, 1> x = gain * z;
  // Joseph form: stays symmetric and positive.
  const Matrix ikh = Matrix::Identity() - gain * hm;
  p_ = ikh * p_ * ikh.transpose() + gain * r.asDiagonal() * gain.transpose();
  p_ = 0.5 * (p_ + p_.transpose());

  // Reset: the estimate less its error, the sensor errors plus theirs.
  s.pos -= earth::position_rate(s.pos, x.segment<3>(ir));  // ENU metres to (φ, λ, h)
  s.vel -= x.segment<3>(iv);
  s.att = (rotation_vector_quaternion(x.segment<3>(ia)) * s.att).normalized();  // C = (I + [φ×])·Ĉ
  nav_.set_state(s);
  bg_ += x.segment<3>(ibg);
  ba_ += x.segment<3>(iba);
  sg_ += x.segment<3>(isg);
  sa_ += x.segment<3>(isa);
}

}  // namespace rimu::eval
