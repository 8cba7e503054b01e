#include "core/rm/rm_engine.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "core/rm/axial_calibration.hpp"
#include "core/rm/bias_estimator.hpp"
#include "core/rm/compensator.hpp"
#include "core/rm/control_point_tracker.hpp"
#include "core/rm/coupling_estimator.hpp"
#include "core/rm/magnet_calibration.hpp"
#include "core/rm/phase_model.hpp"
#include "core/rm/reed_debouncer.hpp"
#include "core/rm/sample_buffer.hpp"

namespace rimu {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap_2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// `paper` is the seed's computation: Eq. 12 mean, no coupling, no axial calibration applied.
RmOptions effective(const RmOptions& o) {
  RmOptions e = o;
  if (e.mode == RmMode::paper) e.bias = BiasMethod::mean;
  return e;
}
}  // namespace

struct RmEngine::Impl {
  explicit Impl(const RmOptions& options)
      : o(effective(options)),
        buf(o.buffer_capacity()),
        deb(o.debounce_s),
        mag(o.magnets, o.magnet_calibration),
        trk(o, mag),
        axial(o),
        bias(o.bias, o.magnets),
        coupling(o.coupling_revs),
        spacing(kTwoPi / o.magnets) {
    st.magnets = o.magnets;
    refresh_magnets();
  }

  RmOptions o;
  RmStatus st;
  SampleBuffer buf;
  ReedDebouncer deb;
  MagnetCalibration mag;
  ControlPointTracker trk;
  AxialCalibration axial;
  BiasEstimator bias;
  CouplingEstimator coupling;
  PhaseModel phase;
  Correction corr;
  double acc_z_mean = 0.0;  ///< running mean of the axial specific force (≈ one revolution)
  double spacing;
  RmSink* sink = nullptr;

  // input stream
  bool have = false;
  double last_t = 0.0, last_rate = 0.0, cum = 0.0;
  double nominal_dt = 0.0;
  int dt_count = 0;
  double last_edge_t = -std::numeric_limits<double>::infinity();
  // motion
  bool moving = false, ever_still = false, ever_moved = false;
  int move_n = 0, still_n = 0;
  double still_since = 0.0, a_still = 0.0;
  // open segment (since the last control point)
  bool seg_open = false, seg_broken = false;
  double seg_t0 = 0.0, seg_a0 = 0.0, seg_alpha0 = 0.0;
  std::int64_t seg_p0 = 0;
  int last_dir = 0;
  double last_rate_est = 0.0;  // |platform rate| from the last segment
  // outputs
  double t_out = 0.0;
  bool t_out_set = false;
  Vector6d acc_int = Vector6d::Zero();
  double acc_known = 0.0;
  bool acc_any = false;
  int acc_cp = -1;
  double theta_hold = 0.0;
  std::uint64_t coupling_last_seg = 0;
  bool magnets_event_sent = false;
  bool axial_event_sent = false;

  // ---------------------------------------------------------------- events, state
  void event(double t, const char* name, std::string detail) {
    RmEvent ev;
    ev.t = t;
    ev.event = name;
    ev.detail = std::move(detail);
    sink->on_event(ev);
  }
  void set_state(RmState s, double t, const char* name, std::string detail) {
    if (st.state == s) return;
    if (st.state == RmState::rotating) leave_rotating();
    st.state = s;
    event(t, name, std::move(detail));
  }
  void leave_rotating() {
    // Nothing held back: what the increment accumulated up to the last control point goes out.
    if (o.mode == RmMode::increment && acc_any) emit_increment();
    theta_hold = wrap_2pi(phase.valid() ? phase.extrapolate(cum) : theta_hold);
  }

  void refresh_magnets() {
    for (int k = 0; k < RmStatus::max_magnets; ++k)
      st.magnet_angles[static_cast<std::size_t>(k)] = k < o.magnets ? mag.angle(k) : 0.0;
    st.magnet_revs = mag.revolutions();
  }

  // ---------------------------------------------------------------- outputs
  void emit(const Output& out) {
    ++st.counters.outputs;
    sink->on_output(out);
  }

  void emit_increment() {
    const double dt = seg_open ? trk.last_t() - t_out : 0.0;
    const double t1 = t_out + dt;
    if (dt > 0.0) emit(make_output(t1, dt, acc_int, acc_known, o.mode, true, st.rev, acc_cp));
    t_out = t1;
    acc_int.setZero();
    acc_known = 0.0;
    acc_any = false;
  }

  // rm:false outputs over [t_out, t_end], each at most passthrough_period_s long.
  void passthrough_until(double t_end) {
    if (!t_out_set) return;
    const double theta = theta_hold;
    auto f = [&](std::size_t i) { return body_integrand(corr, buf[i], theta); };
    while (t_end - t_out > 1e-12) {
      const double u1 = std::min(t_end, t_out + o.passthrough_period_s);
      const Vector6d I = integrate(buf, t_out, u1, f);
      emit(make_output(u1, u1 - t_out, I, 0.0, o.mode, false, st.rev, -1));
      t_out = u1;
    }
  }

  void continuous_output(const BufferedSample& s, double dt) {
    const bool rm = st.state == RmState::rotating && phase.valid();
    const double theta = rm ? phase.extrapolate(s.angle) : theta_hold;
    const Vector6d f = body_integrand(corr, s, theta);
    // The body's axial rate: ω_z' minus the platform's rate, θ̇ (extrapolated).
    const double turn_rate = rm ? phase.rate(s.rate) : 0.0;
    Output out = make_output(s.t, dt, f * dt, turn_rate * dt, o.mode, rm, st.rev, -1);
    if (dt <= 0.0) {  // the very first sample: no interval yet, the rates still hold
      out.acc = f.head<3>();
      out.gyr = f.tail<3>();
      out.gyr.z() -= turn_rate;
    }
    emit(out);
    t_out = s.t;
  }

  // ---------------------------------------------------------------- samples
  void push_sample(const ImuSample& s) {
    ++st.counters.samples;
    if (!std::isfinite(s.t) || !finite(s.acc) || !finite(s.gyr)) {
      ++st.counters.samples_nonfinite;
      return;
    }
    if (have && !(s.t > last_t)) {
      ++st.counters.samples_out_of_order;
      return;
    }
    BufferedSample b;
    b.t = s.t;
    b.acc = s.acc;
    b.gyr = s.gyr;
    b.clipped = (s.status & status_bits::any_clip) != 0;
    b.rate = s.gyr.z() - axial.bias();
    double h = 0.0;
    if (have) {
      h = s.t - last_t;
      if (dt_count >= 4 && h > o.gap_factor * nominal_dt) {
        b.gap_before = true;
        ++st.counters.gaps;
      } else {
        ++dt_count;
        nominal_dt = dt_count <= 16 ? nominal_dt + (h - nominal_dt) / dt_count : 0.99 * nominal_dt + 0.01 * h;
      }
      cum += 0.5 * (last_rate + b.rate) * h;  // trapezoid (item 5 end)
    }
    b.angle = cum;
    if (have && o.mode != RmMode::paper) {
      // ~one revolution of memory: the tilt correction needs the mean axial force only.
      const double tau = st.period_s > 0.0 ? st.period_s : 2.0;
      acc_z_mean += std::min(1.0, h / tau) * (s.acc.z() - acc_z_mean);
    } else if (!have) {
      acc_z_mean = s.acc.z();
    }
    if (b.clipped) ++st.counters.samples_clipped;
    if (!buf.push(b) && seg_open && buf.front().t > seg_t0 && !seg_broken) {
      seg_broken = true;
      ++st.counters.buffer_overflows;
    }
    if (b.gap_before || b.clipped) seg_broken = true;
    if (!have) {
      t_out = s.t;
      t_out_set = true;
    }
    have = true;
    last_t = s.t;
    last_rate = b.rate;

    update_motion(s, b);
    while (auto c = deb.poll(s.t)) handle_closure(*c);
    sync_debouncer_counters();
    check_stall(s.t);

    if (o.mode == RmMode::continuous) {
      continuous_output(buf.back(), h > 0.0 ? h : nominal_dt);
    } else if (st.state != RmState::rotating && s.t - t_out >= o.passthrough_period_s) {
      passthrough_until(s.t);
    }
    trim();
  }

  void trim() {
    double keep = t_out;
    if (seg_open) keep = std::min(keep, seg_t0);
    // Keep the recent past for closures whose edges are still pending.
    keep = std::min(keep, last_t - 0.1 * o.max_rev_period_s);
    buf.drop_before(keep);
  }

  void update_motion(const ImuSample& s, const BufferedSample& b) {
    const double x = std::abs(s.gyr.z() - axial.locked_mean());
    if (x > o.motion_threshold_rad_s) {
      ++move_n;
      still_n = 0;
    } else {
      ++still_n;
      move_n = 0;
    }
    if (!moving && move_n >= 3) {
      moving = true;
      on_motion_start(s.t);
    } else if (moving && still_n >= 3) {
      moving = false;
      still_since = s.t;
    }
    if (!moving) {
      if (st.state == RmState::locked && still_n >= 3) {
        axial.add_locked(s.t, s.acc, s.gyr.z());
        ever_still = true;
        a_still = b.angle;
      }
      const RmState cur = st.state;
      if ((cur == RmState::spinup || cur == RmState::stalled || cur == RmState::rotating) &&
          s.t - still_since >= o.stop_s)
        set_state(RmState::locked, s.t, "rotation_stopped", "the platform stands still");
    }
  }

  void on_motion_start(double t) {
    if (st.state != RmState::locked) return;
    if (!ever_moved) {
      ever_moved = true;
      if (axial.freeze_bias(t)) {
        corr.axial_bias = axial.bias();
        st.axial_bias_valid = true;
        st.axial_bias = axial.bias();
        st.axis_vertical = axial.vertical();
        st.earth_rate_kept = axial.earth_kept();
        event(t, "axial_bias_estimated",
              "axial gyro bias " + std::to_string(axial.bias() * 180.0 / std::numbers::pi * 3600.0) +
                  " deg/h from " + std::to_string(axial.locked_seconds()) + " s locked" +
                  (axial.earth_kept() ? " (Earth's rate kept)" : ""));
      } else if (o.axial_calibration) {
        event(t, "axial_calibration_skipped", "too little locked time before the first turn");
      }
      if (o.index == IndexAcquisition::start) {
        if (ever_still) {
          trk.start_from_rest(a_still);
          theta_hold = 0.0;
          st.index_acquired = true;
        } else {
          set_state(RmState::lost, t, "tracking_lost",
                    "index unknown: the platform was already turning at start (use reed.index wide)");
          ++st.counters.tracking_lost;
          return;
        }
      }
    }
    set_state(RmState::spinup, t, "rotation_started", "the platform turns");
  }

  void check_stall(double t) {
    if (st.state != RmState::rotating && st.state != RmState::spinup) return;
    if (!trk.has_control_point() || last_rate_est <= 0.0) return;
    const double since = t - trk.last_t();
    const double g = std::abs(cum - trk.last_angle()) / (1.0 + axial.scale());
    const double t_int = spacing / last_rate_est;
    const bool stuck = since > o.stall_factor * t_int && g < spacing * (1.0 + o.index_tolerance);
    const bool silent = g > kTwoPi + spacing;
    if (stuck || silent)
      set_state(RmState::stalled, t, "rotation_stalled",
                stuck ? "no control point where one was due" : "no reed closure for a revolution");
  }

  // ---------------------------------------------------------------- edges, closures
  void push_edge(const ReedEdge& e) {
    ++st.counters.edges;
    if (!std::isfinite(e.t) || e.t < last_edge_t || (have && e.t < last_t)) {
      ++st.counters.edges_out_of_order;
      return;
    }
    last_edge_t = e.t;
    deb.push(e);
    sync_debouncer_counters();
  }

  void sync_debouncer_counters() {
    st.counters.edges_debounced = deb.debounced();
    st.counters.edges_lost = deb.lost();
  }

  void handle_closure(const Closure& c) {
    if (!c.intact || !buf.covers(c.t_close) || !buf.covers(c.t_open)) {
      ++st.counters.closures_rejected;
      return;
    }
    const double w0 = buf.rate_at(c.t_close), w1 = buf.rate_at(c.t_open);
    // A closure that began or ended while the platform stood still (or reversed on the
    // magnet) is no control point: its centre is not the magnet's angle (item 3).
    if (std::abs(w0) < o.motion_threshold_rad_s || std::abs(w1) < o.motion_threshold_rad_s ||
        (w0 > 0) != (w1 > 0)) {
      ++st.counters.closures_rejected;
      return;
    }
    // The closure is symmetric about the magnet in angle, not in time: while the rate
    // changes, the edges' time midpoint lies α·h²/(2ω²) off the magnet (h the half-width).
    // At 1.5 s into a 2 s spin-up ramp that is 0.025°, 9 ppm of an 8-revolution axial
    // scale (0.39° of ε_Z over 300 s). So the centre is where the gyro angle is midway
    // between the edges; at a constant rate it is the time midpoint (METHOD.md item 1).
    const double a_close = buf.angle_at(c.t_close), a_open = buf.angle_at(c.t_open);
    ClosureObservation obs;
    obs.angle = 0.5 * (a_close + a_open);
    obs.t = buf.time_at_angle(obs.angle, c.t_close, c.t_open);
    obs.width = std::abs(a_open - a_close);
    const bool was_acquired = trk.acquired();
    const TrackDecision d = trk.on_closure(obs);
    switch (d.kind) {
      case TrackDecision::Kind::waiting: return;
      case TrackDecision::Kind::spurious: ++st.counters.closures_spurious; return;
      case TrackDecision::Kind::lost: enter_lost(obs.t, "closures no longer fit the magnets"); return;
      case TrackDecision::Kind::reacquired:
        ++st.counters.tracking_lost;
        event(obs.t, "tracking_lost", "the wide (index) closure fell on another magnet");
        restart_windows();
        seg_open = false;
        event(obs.t, "tracking_regained", "re-anchored at the index magnet");
        if (st.state == RmState::rotating)
          set_state(RmState::spinup, obs.t, "rm_inactive", "re-acquiring after an index correction");
        break;
      case TrackDecision::Kind::acquired:
        if (st.state == RmState::lost) {
          event(obs.t, "tracking_regained", "index magnet found");
          st.state = RmState::spinup;
        } else {
          event(obs.t, "index_acquired",
                std::string(was_acquired ? "from rest" : "from the wide closure") +
                    ": first control point at magnet " + std::to_string(d.magnet));
        }
        st.index_acquired = true;
        break;
      case TrackDecision::Kind::accepted: break;
    }
    on_control_point(d, obs);
  }

  void restart_windows() {
    bias.reset();
    mag.restart();
  }

  void enter_lost(double t, const char* why) {
    ++st.counters.tracking_lost;
    set_state(RmState::lost, t, "tracking_lost", why);
    restart_windows();
    seg_open = false;
    phase.invalidate();
    st.index_acquired = false;
  }

  bool crosses_used(std::int64_t p_from, std::int64_t p_to) const {
    const int every = o.magnets / o.points;
    const std::int64_t lo = std::min(p_from, p_to), hi = std::max(p_from, p_to);
    // Positions passed, excluding the start: (lo, hi] forwards, [lo, hi) backwards.
    const std::int64_t a = p_to > p_from ? lo + 1 : lo, b = p_to > p_from ? hi : hi - 1;
    for (std::int64_t p = a; p <= b && p - a <= o.magnets; ++p)
      if (floor_div(p, every) * every == p) return true;
    return false;
  }
  bool is_used(std::int64_t p) const {
    const int every = o.magnets / o.points;
    return floor_div(p, every) * every == p;
  }

  void on_control_point(const TrackDecision& d, const ClosureObservation& obs) {
    ++st.counters.edges_ok;
    if (d.steps > 1 || d.steps < -1) st.counters.closures_missed += static_cast<std::uint64_t>(std::abs(d.steps) - 1);
    const std::int64_t p1 = trk.position();
    const std::int64_t p0 = seg_open ? seg_p0 : p1 - d.steps;
    st.rev += static_cast<std::uint64_t>(std::abs(floor_div(p1, o.magnets) - floor_div(p0, o.magnets)));

    bool segment_ok = false;
    if (seg_open && !d.first && d.steps != 0) {
      PhaseSegment seg{seg_t0, obs.t, seg_a0, obs.angle, seg_alpha0, d.known};
      const int dir = d.known > 0 ? 1 : -1;
      bool usable = !seg_broken && (obs.angle - seg_a0) * d.known > 0.0 && buf.front().t <= seg_t0;
      if (last_dir != 0 && dir != last_dir) {
        usable = false;
        restart_windows();
        event(obs.t, "direction_changed", dir > 0 ? "now turning positive" : "now turning negative");
        if (st.state == RmState::rotating)
          set_state(RmState::spinup, obs.t, "rm_inactive", "direction changed: collecting a revolution");
      }
      last_dir = dir;
      segment_ok = usable;
      process_segment(seg, usable, p0, p1, d.magnet);
    }
    // Calibrations that work on whole revolutions.
    if (mag.on_control_point(p1, obs.angle, segment_ok)) {
      refresh_magnets();
      if (!magnets_event_sent) {
        magnets_event_sent = true;
        event(obs.t, "magnets_calibrated", "first revolution of magnet angles");
      }
    }
    if (axial.on_control_point(p1, o.magnets, obs.t, obs.angle, segment_ok)) {
      corr.axial_scale = axial.scale();
      trk.set_axial_scale(axial.scale());
      st.axial_scale_valid = true;
      st.axial_scale = axial.scale();
    }
    if (axial.done() && axial.scale_valid() && !axial_event_sent) {
      axial_event_sent = true;
      char window[96];
      std::snprintf(window, sizeof window, " over %d revolutions from t=%.4f s to t=%.4f s",
                    axial.scale_revs(), axial.scale_t0(), axial.scale_t1());
      event(obs.t, "axial_calibrated",
            "axial bias " + std::to_string(axial.bias() * 180.0 / std::numbers::pi * 3600.0) +
                " deg/h, scale error " + std::to_string(axial.scale() * 100.0) + " %" + window);
    }
    // The new anchor.
    seg_open = true;
    seg_broken = false;
    seg_t0 = obs.t;
    seg_a0 = obs.angle;
    seg_p0 = p1;
    seg_alpha0 = mag.angle(d.magnet);
    phase.anchor(seg_alpha0, obs.angle);
    if (!segment_ok && d.first) phase.set_scale(1.0 / (1.0 + axial.scale()));
    st.magnet = d.magnet;
    st.last_cp_t = obs.t;
    st.direction = trk.direction();
  }

  void process_segment(const PhaseSegment& seg, bool usable, std::int64_t p0, std::int64_t p1, int magnet) {
    HarmonicSums hs;
    const std::size_t i0 = buf.upper_index(seg.t0), i1 = buf.upper_index(seg.t1);
    if (usable) {
      for (std::size_t i = i0; i < i1; ++i) {
        const BufferedSample& s = buf[i];
        hs.add(PhaseModel::theta(seg, s.angle), s.rate, s.acc.head<2>(), s.gyr.head<2>());
      }
    }
    bias.add_segment(hs, seg.delta, seg.duration(), usable);
    phase.set_scale(seg.scale());
    last_rate_est = std::abs(seg.delta) / seg.duration();
    st.rate_rad_s = seg.delta / seg.duration();
    if (const auto sol = bias.solve()) {
      corr.sol = *sol;
      Eigen::Vector2d gc = Eigen::Vector2d::Zero(), ac = Eigen::Vector2d::Zero();
      if (o.mode != RmMode::paper) {
        switch (o.coupling) {
          case CouplingMethod::joint:
            if (sol->first_seg > coupling_last_seg) {  // one update per revolution, no overlap
              coupling.add_window(sol->sums);
              coupling_last_seg = sol->last_seg;
            }
            gc = coupling.c();
            break;
          case CouplingMethod::axis:
            gc = sol->gyr_c_axis;
            ac = sol->acc_c_axis;
            break;
          case CouplingMethod::none: break;
        }
      }
      corr.sol.set_coupling(gc, ac);
      if (o.mode != RmMode::paper) corr.set_axis(gc, acc_z_mean);
      st.bias_valid = true;
      st.acc_bias = corr.sol.acc_b;
      st.gyr_bias = corr.sol.gyr_b;
      st.gyr_coupling = corr.sol.gyr_c;
      st.acc_coupling = corr.sol.acc_c;
      st.period_s = sol->period;
    }

    // Outputs for this segment.
    const bool rotating = st.state == RmState::rotating;
    if (rotating && o.mode == RmMode::increment) {
      const double u0 = std::max(seg.t0, t_out);
      auto f = [&](std::size_t i) { return body_integrand(corr, buf[i], PhaseModel::theta(seg, buf[i].angle)); };
      acc_int += integrate(buf, u0, seg.t1, f);
      // Known platform turn over [u0, t1] (all of Δ unless the output began inside).
      acc_known += PhaseModel::theta(seg, seg.a1) - PhaseModel::theta(seg, buf.angle_at(u0));
      acc_any = true;
      acc_cp = magnet;
      if (crosses_used(p0, p1)) emit_increment();
    } else if (rotating && o.mode == RmMode::paper && is_used(p1) && corr.sol.valid) {
      emit_paper(seg.t1, magnet, seg.delta > 0 ? 1 : -1);
    }
    // RM becomes active once a revolution's bias solution exists.
    if ((st.state == RmState::spinup || st.state == RmState::stalled) && corr.sol.valid && usable &&
        bias.window_complete()) {
      if (o.mode != RmMode::continuous) passthrough_until(seg.t1);
      t_out = std::max(t_out, seg.t1);
      acc_int.setZero();
      acc_known = 0.0;
      acc_any = false;
      set_state(RmState::rotating, seg.t1, "rm_active", "rotation compensation active");
    } else if (st.state == RmState::stalled) {
      set_state(RmState::spinup, seg.t1, "rotation_resumed", "control points again");
    }
  }

  void emit_paper(double t1, int magnet, int dir) {
    // Eq. 13/14: the raw sample at the control point, minus the Eq. 12 bias, rotated with
    // the nominal C_S^B(k); axial: minus 2π/T.
    const std::size_t j = buf.upper_index(t1);
    if (j == 0 || j >= buf.size()) return;
    const BufferedSample& a = buf[j - 1];
    const BufferedSample& b = buf[j];
    const double w = (t1 - a.t) / (b.t - a.t);
    Eigen::Vector3d acc = (1.0 - w) * a.acc + w * b.acc;
    Eigen::Vector3d gyr = (1.0 - w) * a.gyr + w * b.gyr;
    acc.head<2>() -= corr.sol.acc_b;
    gyr.head<2>() -= corr.sol.gyr_b;
    const double nominal = kTwoPi * magnet / o.magnets;
    acc = rotate_z(nominal, acc);
    gyr = rotate_z(nominal, gyr);
    gyr.z() -= dir * kTwoPi / corr.sol.period;
    const double dt = t1 - t_out;
    Output out;
    out.t = t1;
    out.dt = dt;
    out.acc = acc;
    out.gyr = gyr;
    out.dv = acc * dt;
    out.dth = gyr * dt;
    out.mode = o.mode;
    out.rm = true;
    out.rev = st.rev;
    out.cp = magnet;
    emit(out);
    t_out = t1;
  }

  void finish() {
    deb.flush();
    while (auto c = deb.poll(std::numeric_limits<double>::infinity())) handle_closure(*c);
    sync_debouncer_counters();
    if (!have || o.mode == RmMode::continuous) return;
    if (st.state == RmState::rotating) {
      if (o.mode == RmMode::increment && acc_any) emit_increment();
      theta_hold = wrap_2pi(phase.valid() ? phase.extrapolate(cum) : theta_hold);
    }
    passthrough_until(last_t);
  }
};

RmEngine::RmEngine(const RmOptions& options) : impl_(std::make_unique<Impl>(options)) {}
RmEngine::~RmEngine() = default;

void RmEngine::push_sample(const ImuSample& s, RmSink& sink) {
  impl_->sink = &sink;
  impl_->push_sample(s);
}
void RmEngine::push_edge(const ReedEdge& e, RmSink& sink) {
  impl_->sink = &sink;
  impl_->push_edge(e);
}
void RmEngine::finish(RmSink& sink) {
  impl_->sink = &sink;
  impl_->finish();
}
const RmStatus& RmEngine::status() const { return impl_->st; }
const RmOptions& RmEngine::options() const { return impl_->o; }

}  // namespace rimu
