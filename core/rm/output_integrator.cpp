#include "core/rm/output_integrator.hpp"

#include <algorithm>

#include "core/units.hpp"

namespace rimu {

void OutputIntegrator::passthrough_until(const SampleBuffer& buf, const Correction& k, double t_end,
                                         std::uint64_t rev, Emit& e) {
  if (!started_) return;
  const double theta = theta_hold_;
  auto f = [&](std::size_t i) { return body_integrand(k, buf[i], theta); };
  while (t_end - t_out_ > 1e-12) {
    // Across a gap in the samples one output spans it, to the sample after it: a time jump
    // of the input would otherwise make gap / passthrough_period_s outputs in one call (2
    // million for 10⁶ s), and none at all where t_out_ + period rounds to t_out_ (t ≳ 10¹⁶).
    const std::size_t next = buf.upper_index(t_out_);
    const double t_next = next < buf.size() ? buf[next].t : t_end;
    const double u1 = std::min(t_end, std::max(t_out_ + o_.passthrough_period_s, t_next));
    const Vector6d I = integrate(buf, t_out_, u1, f);
    // White noise: N²·dt (trapezoid weights h over samples of noise N²/h); θ is held.
    e.output(make_output(u1, u1 - t_out_, I, 0.0, o_.mode, false, rev, -1), IncrementExposure{u1 - t_out_, 0.0});
    t_out_ = u1;
  }
}

void OutputIntegrator::continuous(const BufferedSample& s, double dt, double sample_dt, bool rm,
                                  const PhaseModel& phase, const Correction& k, std::uint64_t rev, Emit& e) {
  const double theta = rm ? phase.extrapolate(s.angle) : theta_hold_;
  const Vector6d f = body_integrand(k, s, theta);
  // The body's axial rate: ω_z' minus the platform's rate, θ̇ (extrapolated).
  const double turn_rate = rm ? phase.rate(s.rate) : 0.0;
  Output out = make_output(s.t, dt, f * dt, turn_rate * dt, o_.mode, rm, rev, -1);
  if (dt <= 0.0) {  // the very first sample: no interval yet, the rates still hold
    out.acc = f.head<3>();
    out.gyr = f.tail<3>();
    out.gyr.z() -= turn_rate;
  }
  // One sample (noise N²/sample_dt) held over dt; axially the body rate is what the last
  // segment's (or the calibration's) gyro angle left of the platform's turn: its noise is
  // a mean's over that span.
  IncrementExposure x{sample_dt > 0.0 ? dt * dt / sample_dt : dt, turn_rate * dt};
  if (rm && phase.span_s() > 0.0) x.axial_white_s = dt * dt / phase.span_s();
  e.output(out, x);
  t_out_ = s.t;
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
    e.output(make_output(t_out_ + dt, dt, acc_int_, acc_known_, o_.mode, true, rev, acc_cp_),
             IncrementExposure{dt, acc_known_});
  t_out_ += dt;
  acc_int_.setZero();
  acc_known_ = 0.0;
  acc_any_ = false;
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
  out.t = t1;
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
  IncrementExposure x{dt * dt * ((1.0 - w) * (1.0 - w) + w * w) / h, 0.0};
  x.axial_extra = dt * dt * rate_scatter;
  e.output(out, x);
  t_out_ = t1;
}

void OutputIntegrator::activate(const SampleBuffer& buf, const Correction& k, double t1, std::uint64_t rev,
                                Emit& e) {
  if (o_.mode != RmMode::continuous) passthrough_until(buf, k, t1, rev, e);
  t_out_ = std::max(t_out_, t1);
  acc_int_.setZero();
  acc_known_ = 0.0;
  acc_any_ = false;
}

}  // namespace rimu
