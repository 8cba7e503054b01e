#include "core/rm/output_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace rimu {

double OutputIntegrator::passthrough_end(const SampleBuffer& buf, double t_end) const {
  // Across a gap in the samples one output spans it, to the sample after it: a time jump
  // of the input would otherwise make gap / passthrough_period_s outputs in one call (2
  // million for 10⁶ s), and none at all where t_out_ + period rounds to t_out_ (t ≳ 10¹⁶).
  const std::size_t next = buf.upper_index(t_out_);
  const double t_next = next < buf.size() ? buf[next].t : t_end;
  return std::min(t_end, std::max(t_out_ + o_.passthrough_period_s, t_next));
}

void OutputIntegrator::passthrough_until(const SampleBuffer& buf, const Correction& k, double t_end,
                                         std::uint64_t rev, Emit& e) {
  if (!started_) return;
  const double theta = theta_hold_;
  auto f = [&](std::size_t i) { return body_integrand(k, buf[i], theta); };
  while (t_end - t_out_ > 1e-12) {
    const double u1 = passthrough_end(buf, t_end);
    const Vector6d I = integrate(buf, t_out_, u1, f);
    // White noise: N²·dt (trapezoid weights h over samples of noise N²/h); θ is held.
    e.output(make_output(u1 - t_out_, I, 0.0, o_.mode, false, rev, -1), u1, IncrementExposure{u1 - t_out_, 0.0});
    t_out_ = u1;
  }
}

void OutputIntegrator::continuous(const BufferedSample& s, double dt, double sample_dt, bool rm,
                                  const PlatformTurn& p, const Correction& k, std::uint64_t rev, Emit& e) {
  const double theta = rm ? p.theta : theta_hold_;
  const Vector6d f = body_integrand(k, s, theta);
  // The body's axial rate: ω_z' minus the platform's rate.
  const double turn_rate = rm ? p.rate : 0.0;
  Output out = make_output(dt, f * dt, turn_rate * dt, o_.mode, rm, rev, -1);
  if (dt <= 0.0) {  // the very first sample: no interval yet, the rates still hold
    out.acc = f.head<3>();
    out.gyr = f.tail<3>();
    out.gyr.z() -= turn_rate;
  }
  // One sample (noise N²/sample_dt) held over dt. Axially the platform model's rate leaves
  // the sample's own noise; a gyro-scaled rate (PhaseModel) leaves what its scale's span of
  // gyro data left of the platform's turn: the noise of a mean over that span.
  IncrementExposure x{sample_dt > 0.0 ? dt * dt / sample_dt : dt, turn_rate * dt};
  if (rm && p.gyro_span_s > 0.0) x.axial_white_s = dt * dt / p.gyro_span_s;
  if (rm) add_mode_error(x, dt);
  e.output(out, s.stamp, x);
  t_out_ = s.stamp;
}

void OutputIntegrator::add_continuous_sample(ContinuousError& c, const Vector6d& f, double t, bool first, double d,
                                             double rate_delta, bool rate_noisy, bool interval) const {
  Vector6d lag;
  lag << -d * f(1), d * f(0), 0.0, -d * f(4), d * f(3), rate_delta;
  c.lag2 += lag.cwiseAbs2();
  // Holding a point sample over (t − h, t] against the trapezoid: (f_i − f_{i−1})·h/2. An
  // interval mean held over its own interval is that interval's integral: no hold error.
  if (!first) {
    if (!interval) {
      c.hold2 += (0.5 * (f - c.prev)).cwiseAbs2();
      c.inv_h += 1.0 / (t - c.prev_t);
    }
    if (rate_noisy) c.axial_noise_h += 1.0 / (t - c.prev_t);
  }
  c.prev = f;
  c.prev_t = t;
}

void OutputIntegrator::finish_continuous(const ContinuousError& c, std::size_t count, const PhaseSegment& seg) {
  const double n = static_cast<double>(count), m = n - 1.0;
  const double ng2 = o_.gyro_noise_density * o_.gyro_noise_density;
  const double na2 = o_.acc_noise_density * o_.acc_noise_density;
  // Noise in those differences: (f_i − f_{i−1})/2 holds two samples' noise, N²/(2h) a
  // sample; the axial rates' two scales that of means over the two segments' gyro data,
  // or, the model's rate against a gyro phase, the sample's own N²/h.
  // The noise share's spread: a mean of m squares of Gaussian noise (√2·share/√m).
  Vector6d noise;
  noise.head<3>().setConstant(na2 * 0.5 * c.inv_h / m);
  noise.tail<3>().setConstant(ng2 * 0.5 * c.inv_h / m);
  Vector6d excess = c.lag2 / n + c.hold2 / m - noise;
  if (c.gyro_span_s > 0.0) excess(5) -= ng2 * (1.0 / seg.duration() + 1.0 / c.gyro_span_s);
  excess(5) -= ng2 * c.axial_noise_h / n;
  mode_err_.add(excess, noise * std::sqrt(2.0 / m));
}

void OutputIntegrator::clear_pending() {
  acc_int_.setZero();
  acc_known_ = 0.0;
  acc_any_ = false;
}

void OutputIntegrator::add_mode_error(IncrementExposure& x, double dt) const {
  const Vector6d v = dt * dt * mode_err_.rate_var();
  x.dv_extra += v.head<3>();
  x.dth_extra += v.tail<3>();
}

void OutputIntegrator::add_segment(const SampleBuffer& buf, const Correction& k, const PhaseSegment& seg,
                                   int magnet) {
  const double u0 = std::max(seg.t0, t_out_);
  const SegmentPhase phase(seg);
  auto f = [&](std::size_t i) { return body_integrand(k, buf[i], phase.theta(buf[i].angle, buf[i].t)); };
  acc_int_ += integrate(buf, u0, seg.t1, f);
  // Known platform turn over [u0, t1] (all of Δ unless the output began inside).
  acc_known_ += seg.alpha0 + seg.delta - phase.theta(buf.angle_at(u0), u0);
  acc_any_ = true;
  acc_cp_ = magnet;
}

void OutputIntegrator::emit_increment(double t1, std::uint64_t rev, Emit& e) {
  const double dt = acc_any_ ? t1 - t_out_ : 0.0;
  if (dt > 0.0)
    e.output(make_output(dt, acc_int_, acc_known_, o_.mode, true, rev, acc_cp_), t_out_ + dt,
             IncrementExposure{dt, acc_known_});
  t_out_ += dt;
  clear_pending();
}

void OutputIntegrator::emit_paper(const SampleBuffer& buf, const Correction& k, double t1, int magnet, int dir,
                                  double period, double rate_scatter, std::uint64_t rev, Emit& e) {
  // Eq. 13/14: the raw sample at the control point, minus the Eq. 12 bias, rotated with
  // the nominal C_S^B(k); axial: minus 2π/T.
  const std::size_t j = buf.upper_index(t1);
  if (j == 0 || j >= buf.size()) return;
  const BufferedSample& a = buf[j - 1];
  const BufferedSample& b = buf[j];
  const double w = (t1 - a.t) / (b.t - a.t);
  Eigen::Vector3d acc = (1.0 - w) * a.acc + w * b.acc;
  Eigen::Vector3d gyr = (1.0 - w) * a.gyr + w * b.gyr;
  acc.head<2>() -= k.acc_b0;
  gyr.head<2>() -= k.gyr_b0;
  const double nominal = two_pi * magnet / o_.magnets;
  acc = rotate_z(nominal, acc);
  gyr = rotate_z(nominal, gyr);
  gyr.z() -= dir * two_pi / period;
  const double dt = t1 - t_out_;
  Output out;
  out.dt = dt;
  out.acc = acc;
  out.gyr = gyr;
  out.dv = acc * dt;
  out.dth = gyr * dt;
  out.mode = o_.mode;
  out.rm = true;
  out.rev = rev;
  out.cp = magnet;
  // The sample interpolated at t1, held over dt: its noise N²/(b.t − a.t) weighted
  // (1 − w)² + w²; the bias error is turned by the fixed nominal angle only. Axially Eq. 14
  // takes the sample's rate for the revolution's mean: it errs by the rate's scatter over
  // the revolution (ripple, METHOD.md): rate_scatter, its variance beyond the noise.
  const double h = b.t - a.t;
  const double c = (1.0 - w) * (1.0 - w) + w * w;
  IncrementExposure x{dt * dt * c / h, 0.0};
  // How the body's motion changed over dt: the held increment against the segments'
  // integral (add_segment) over the same interval, beyond the noise of both, N²(c/h + 1/dt).
  // Not the axial gyro: its raw rate is Eq. 14's, its error the ripple below.
  if (acc_any_ && dt > 0.0) {
    Vector6d held;
    held << out.dv, out.dth;
    Vector6d noise;  // one square of Gaussian noise: its spread is √2 × its mean
    noise.head<3>().setConstant(o_.acc_noise_density * o_.acc_noise_density * (c / h + 1.0 / dt));
    noise.tail<3>().setConstant(o_.gyro_noise_density * o_.gyro_noise_density * (c / h + 1.0 / dt));
    Vector6d excess = ((held - acc_int_) / dt).cwiseAbs2() - noise;
    excess(5) = 0.0;
    noise(5) = 0.0;
    mode_err_.add(excess, std::sqrt(2.0) * noise);
  }
  add_mode_error(x, dt);
  x.dth_extra.z() += dt * dt * rate_scatter;
  e.output(out, t1, x);
  t_out_ = t1;
  clear_pending();
}

void OutputIntegrator::activate(const SampleBuffer& buf, const Correction& k, double t1, std::uint64_t rev,
                                Emit& e) {
  if (o_.mode != RmMode::continuous) passthrough_until(buf, k, t1, rev, e);
  t_out_ = std::max(t_out_, t1);
  clear_pending();
}

}  // namespace rimu
