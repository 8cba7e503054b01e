#pragma once
// Output integration of the RM core: the `increment`, `paper`, `continuous` and
// pass-through (rm: false) outputs, tiling time (each starts where the previous ended).
#include <cstdint>

#include "core/output.hpp"
#include "core/rm/compensator.hpp"
#include "core/rm/increment_variance.hpp"
#include "core/rm/mode_error.hpp"
#include "core/rm/phase_model.hpp"
#include "core/rm/ripple_profile.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/sample_buffer.hpp"

namespace rimu {

class OutputIntegrator {
 public:
  /// Where outputs go (set by the engine before each call that may emit).
  struct Emit {
    virtual ~Emit() = default;
    /// `t`: the interval's end in the engine's seconds (the engine sets out.t_ns from it);
    /// `x`: how the interval was formed, for its variance (IncrementVariance).
    virtual void output(const Output& out, double t, const IncrementExposure& x) = 0;
  };

  explicit OutputIntegrator(const RmOptions& o) : o_(o) {}

  /// The first sample's time: outputs start there.
  void start(double t) {
    t_out_ = t;
    started_ = true;
  }
  bool started() const { return started_; }
  double t_out() const { return t_out_; }
  /// Platform angle used while not rotating (0 while locked at start: S = B).
  double theta_hold() const { return theta_hold_; }
  void set_theta_hold(double theta) { theta_hold_ = theta; }
  bool pending() const { return acc_any_; }

  /// rm:false outputs over [t_out, t_end], each at most passthrough_period_s long, except
  /// that one output spans a gap in the samples (from t_out to the sample after it).
  void passthrough_until(const SampleBuffer& buf, const Correction& k, double t_end, std::uint64_t rev, Emit& e);
  /// The same, with the platform still turning at its known angle `theta_at(t)` (the
  /// replay's end after the last control point): each sample turned by its own angle, the
  /// platform's turn over each output taken out of its axial increment. A held angle would
  /// leave the in-plane signal turned by half the turn since the control point.
  template <class ThetaAt>
  void passthrough_turning(const SampleBuffer& buf, const Correction& k, double t_end, std::uint64_t rev,
                           ThetaAt&& theta_at, Emit& e);
  /// `continuous`: the newest sample, corrected and rotated with the platform's angle `p`,
  /// its axial rate less the platform's (`rm`; else held at theta_hold); `sample_dt` the
  /// nominal sample interval (the sample's noise is that of 1/sample_dt).
  void continuous(const BufferedSample& s, double dt, double sample_dt, bool rm, const PlatformTurn& p,
                  const Correction& k, std::uint64_t rev, Emit& e);
  /// `continuous`, at a control point: what the outputs of the closed segment `seg` erred
  /// by against the segment's own phase and platform rate (`used(sample)` gives the angle
  /// and rate they took), and by holding each sample over its interval; the next outputs'
  /// variances carry it (ModeErrorEstimate).
  template <class Used>
  void measure_continuous(const SampleBuffer& buf, const Correction& k, const PhaseSegment& seg, Used&& used);
  /// `increment` and `paper`: adds the closed segment (from t_out if it began inside) to
  /// the output (in `paper` the yardstick of the held sample).
  void add_segment(const SampleBuffer& buf, const Correction& k, const PhaseSegment& seg, int magnet);
  /// `increment`: emits what was added, ending at the last control point t1.
  void emit_increment(double t1, std::uint64_t rev, Emit& e);
  /// `paper` (Eq. 13/14) at control point t1 of magnet `magnet`: bias = the Eq. 12 mean;
  /// `rate_scatter` the variance of the axial rate over the revolution beyond its noise
  /// [rad²/s²] (what Eq. 14's constant rate leaves out).
  void emit_paper(const SampleBuffer& buf, const Correction& k, double t1, int magnet, int dir, double period,
                  double rate_scatter, std::uint64_t rev, Emit& e);
  /// RM becomes active at t1: what was before goes out as pass-through, nothing is pending.
  void activate(const SampleBuffer& buf, const Correction& k, double t1, std::uint64_t rev, Emit& e);

 private:
  const RmOptions& o_;
  bool started_ = false;
  double t_out_ = 0.0;
  double theta_hold_ = 0.0;
  /// The end of the next pass-through output from t_out_: passthrough_period_s later, or
  /// across a gap in the samples to the sample after it.
  double passthrough_end(const SampleBuffer& buf, double t_end) const;
  Vector6d acc_int_ = Vector6d::Zero();
  double acc_known_ = 0.0;
  bool acc_any_ = false;
  int acc_cp_ = -1;
  ModeErrorEstimate mode_err_;

  /// Nothing added since the last output (acc_int_, acc_known_, acc_any_).
  void clear_pending();
  /// dt² × the measured mode error (ModeErrorEstimate) as the exposure's extra terms.
  void add_mode_error(IncrementExposure& x, double dt) const;
  /// measure_continuous's sums over the samples [i0, i1) into the mode error.
  struct ContinuousError {
    Vector6d lag2 = Vector6d::Zero(), hold2 = Vector6d::Zero();
    Vector6d prev = Vector6d::Zero();
    double prev_t = 0.0, inv_h = 0.0;
    double axial_noise_h = 0.0;  ///< Σ 1/h of samples whose two axial rates differ by their noise
    double gyro_span_s = 0.0;
  };
  /// `interval`: the sample is its interval's mean, which held over the interval is exact
  /// (no hold error against the trapezoid).
  void add_continuous_sample(ContinuousError& c, const Vector6d& f, double t, bool first, double d,
                             double rate_delta, bool rate_noisy, bool interval) const;
  void finish_continuous(const ContinuousError& c, std::size_t n, const PhaseSegment& seg);
};

template <class ThetaAt>
void OutputIntegrator::passthrough_turning(const SampleBuffer& buf, const Correction& k, double t_end,
                                           std::uint64_t rev, ThetaAt&& theta_at, Emit& e) {
  if (!started_) return;
  auto f = [&](std::size_t i) { return body_integrand(k, buf[i], theta_at(buf[i].t)); };
  while (t_end - t_out_ > 1e-12) {
    const double u1 = passthrough_end(buf, t_end);
    const Vector6d I = integrate(buf, t_out_, u1, f);
    const double turn = theta_at(u1) - theta_at(t_out_);
    e.output(make_output(u1 - t_out_, I, turn, o_.mode, false, rev, -1), u1, IncrementExposure{u1 - t_out_, turn});
    t_out_ = u1;
  }
}

template <class Used>
void OutputIntegrator::measure_continuous(const SampleBuffer& buf, const Correction& k, const PhaseSegment& seg,
                                          Used&& used) {
  const std::size_t i0 = buf.upper_index(seg.t0), i1 = buf.upper_index(seg.t1);
  if (i1 <= i0 + 1 || !(seg.duration() > 0.0)) return;
  const SegmentPhase in_seg(seg);
  ContinuousError c;
  for (std::size_t i = i0; i < i1; ++i) {
    const BufferedSample& s = buf[i];
    // The segment's view of the sample (θ inside the closed segment, the platform's rate
    // by its known turn) against what the output took: rotated by δ = θ_out − θ more, an
    // in-plane vector f moves by δ·(−f_y, f_x) (δ ≪ 1).
    const double theta = in_seg.theta(s.angle, s.t);
    const PlatformTurn p = used(s);
    c.gyro_span_s = p.gyro_span_s;
    Vector6d f = body_integrand(k, s, theta);
    const double seg_rate = in_seg.rate(s.rate, theta);
    f(5) -= seg_rate;
    // A gyro-scaled rate on both sides: their difference is the two scales' (means over
    // the segments); the model's rate against the gyro phase's holds the sample's noise.
    add_continuous_sample(c, f, s.t, i == i0, p.theta - theta, seg_rate - p.rate,
                          p.gyro_span_s <= 0.0 && seg.ripple == nullptr, s.interval);
  }
  finish_continuous(c, i1 - i0, seg);
}

}  // namespace rimu
