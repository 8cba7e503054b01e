#include "core/rm/rm_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rm/axial_calibration.hpp"
#include "core/rm/axial_stillness.hpp"
#include "core/rm/axial_zupt.hpp"
#include "core/rm/axis_azimuth.hpp"
#include "core/rm/bias_estimator.hpp"
#include "core/rm/bias_tracker.hpp"
#include "core/rm/compensator.hpp"
#include "core/rm/control_point_tracker.hpp"
#include "core/rm/increment_variance.hpp"
#include "core/rm/coupling_learner.hpp"
#include "core/rm/gyro_g_sensitivity.hpp"
#include "core/rm/in_plane_scale.hpp"
#include "core/rm/input_conditioner.hpp"
#include "core/rm/magnet_calibration.hpp"
#include "core/rm/output_integrator.hpp"
#include "core/rm/phase_model.hpp"
#include "core/rm/platform_angle.hpp"
#include "core/rm/reed_debouncer.hpp"
#include "core/rm/ripple_profile.hpp"
#include "core/rm/sample_buffer.hpp"
#include "core/rm/segment.hpp"
#include "core/rm/turn_detector.hpp"
#include "core/rm/vehicle_dynamics.hpp"
#include "core/device_time.hpp"
#include "core/floor_div.hpp"
#include "core/units.hpp"

namespace rimu {

namespace {

double wrap_2pi(double a) {
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

// The mode's policy, chosen once: `paper` is the seed's computation — Eq. 12 mean, no
// coupling and no lever arm, no rate profile, no standstill refreshes of the axial bias or
// accelerometer, no saved constants, no vehicle dynamics; the extended modes use them all
// (as configured). What remains of `paper` below is `RmOptions::mode` where it selects
// an output form, and `aware` (the vehicle's state matters).
RmOptions effective(const RmOptions& o) {
  RmOptions e = o;
  if (e.mode == RmMode::paper) {
    e.bias = BiasMethod::mean;
    e.coupling = CouplingMethod::none;
    e.lever_arm_m.setZero();
    e.ripple_phase = false;
    e.axial_zupt = false;
  }
  return e;
}

/// The in-plane gyro mean over the current locked period (the coupling's lock reference).
struct LockedGyroMean {
  double n = 0.0, t0 = 0.0, t1 = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  void add(double t, const Eigen::Vector2d& g) {
    if (n == 0.0) t0 = t;
    t1 = t;
    sum += g;
    n += 1.0;
  }
  void clear() { *this = LockedGyroMean{}; }
  double seconds() const { return n > 1.0 ? t1 - t0 : 0.0; }
};

/// What the engine itself decides or latches, which no component holds: its state machine,
/// the revolution count, the counters, the last control point, rm_quality, and the moments
/// some figures are reported at. RmStatus is assembled from it and the components
/// (RmEngine::Impl::status); each field means what the RmStatus field of that name does.
struct EngineState {
  RmState state = RmState::locked;
  std::uint64_t rev = 0;
  RmCounters counters;  ///< edges_debounced, edges_lost: the debouncer's, copied as they change
  // The last segment of non-zero duration, and the last bias solution (on_bias_solution).
  double rate_rad_s = 0.0;  ///< its mean platform rate, signed [rad/s] (0: none yet)
  double period_s = 0.0;    ///< the solution's revolution period [s] (0: none yet)
  /// The solution window's mean axial rate and its RMS [rad/s]: the in-plane biases are
  /// reported at them (what the sensor shows while turning).
  double bias_rate_gyr = 0.0, bias_rate_acc = 0.0;
  bool index_acquired = false;
  // The last control point.
  int magnet = -1;
  int direction = 0;
  double last_cp_t = 0.0;
  // rm_quality (update_quality): its verdict and what the installation's learning waits for.
  bool rm_good = false;
  RmCause rm_quality_reason = RmCause::not_rotating;
  const char* waiting_for = "";
  int axial_bias_updates = 0;  ///< standstill updates of the axial bias (AxialZupt)
  // The axial accelerometer's error: what it waits for or holds, and the quiet standing
  // seconds behind the value applied (AxialAccelerometer; or the saved constants').
  GravityFitState axial_acc_state = GravityFitState::no_site;
  double axial_acc_s = 0.0;
};
}  // namespace

struct RmEngine::Impl : OutputIntegrator::Emit {
  Impl(const RmOptions& options, RmSink& sink_, const InstallationCalibration* saved)
      : o(effective(options)),
        aware(o.mode != RmMode::paper),
        ic(o),
        buf(o.buffer_capacity()),
        deb(o.debounce_s),
        mag(o.magnets, o.magnet_calibration),
        trk(o, mag),
        axial(o),
        bias(o.bias),
        tracker(o.bias_revs, o.magnets),
        coupling(o),
        zupt(o),
        stillness(o.gyro_noise_density, o.magnets),
        axial_acc(o),
        scale(o),
        gsens(o),
        vd(o),
        turn(o.motion_threshold_rad_s),
        out(o),
        platform(o.magnets),
        variance(TriadErrorModel{o.gyro_noise_density, o.gyro_bias_instability, o.gyro_bias_corr_time_s,
                                 o.gyro_bias_spread},
                 TriadErrorModel{o.acc_noise_density, o.acc_bias_instability, o.acc_bias_corr_time_s,
                                 o.acc_bias_spread}),
        spacing(two_pi / o.magnets),
        sink(&sink_) {
    st.axial_acc_state = o.axial_acc && axial_acc.site_known() ? GravityFitState::learning : GravityFitState::no_site;
    if (saved && saved->any() && saved->validate(o.magnets)) load(*saved);
  }

  RmOptions o;
  /// Not `paper`: the vehicle's state matters (vehicle dynamics, standstill-only learning,
  /// saved constants, the quality's checks) and the in-plane bias is tracked, not Eq. 12's.
  const bool aware;
  EngineState st;
  InputConditioner ic;
  SampleBuffer buf;
  ReedDebouncer deb;
  MagnetCalibration mag;
  ControlPointTracker trk;
  AxialCalibration axial;
  BiasEstimator bias;
  BiasTracker tracker;
  CouplingLearner coupling;
  AxialZupt zupt;
  AxialStillness stillness;  ///< whole standing revolutions that agree, for `zupt`
  /// Where a non-vertical axis points after the vehicle's turns (the Earth's part of a
  /// standstill's axial rate); with `site.latitude_deg` and `site.axis_azimuth_deg` only.
  std::optional<AxisAzimuth> azimuth;
  AxialAccelerometer axial_acc;
  InPlaneScale scale;      ///< the in-plane accelerometers' common scale (horizontal axis)
  GyroGSensitivity gsens;  ///< the in-plane gyros' unmodulated g-sensitivity (horizontal axis)
  VehicleDynamics vd;
  TurnDetector turn;
  OutputIntegrator out;
  RippleProfile ripple;
  PhaseModel phase;          ///< θ from the axial gyro (standing, no profile learned yet)
  PlatformAngle platform;    ///< θ from the control points and the profile (`continuous`)
  Correction corr;
  IncrementVariance variance;
  BiasReference in_plane_ref;  ///< what corr's x/y bias is the mean of (for the variances)
  BiasReference axial_ref;     ///< … and its axial bias
  BiasReference axial_acc_ref; ///< … and the axial accelerometer's (AxialAccelerometer)
  double rate_scatter = 0.0;   ///< axial rate's variance over the last revolution beyond the noise
  LockedGyroMean locked_gyr;
  double spacing;
  RmSink* sink;  ///< given at construction
  InstallationCalibration saved_;  // what was loaded (kept for installation())
  bool loaded = false;

  // Device time inside the math: seconds since `epoch`, the first input's device time, so
  // the doubles stay small whatever the device time (issue 21 item 4). Converted once where
  // a sample or an edge enters (since_epoch) and where an output, event or status leaves.
  DeviceNs epoch = 0;
  bool have_epoch = false;
  double since_epoch(DeviceNs t) {
    if (!have_epoch) {
      epoch = t;
      have_epoch = true;
    }
    return seconds_between(epoch, t);
  }
  double device_seconds(double t) const { return to_seconds(add_seconds(epoch, t)); }

  double last_edge_t = -std::numeric_limits<double>::infinity();
  bool ever_still = false, ever_moved = false;
  bool regaining = false;  ///< locked after `lost`: the next start from rest regains the tracking
  bool rest_on_magnet = false;  ///< the reed was closed at the last still sample of a lock
  double a_still = 0.0;
  // open segment (since the last control point)
  bool seg_open = false, seg_broken = false;
  double seg_t0 = 0.0, seg_a0 = 0.0, seg_alpha0 = 0.0;
  std::int64_t seg_p0 = 0;
  int last_dir = 0;
  double last_rate_est = 0.0;  // |platform rate| from the last segment
  bool magnets_event_sent = false, axial_event_sent = false, coupling_event_sent = false;
  bool zupt_event_sent = false;  // one axial_bias_updated event per standstill
  bool zupt_uncalibrated = false;  // `zupt` runs without a start-up bias (no lock yet)
  double zupt_standing_s = 0.0;       // standing time this standstill measured
  double zupt_stop_start_bias = 0.0;  // the axial bias when it began
  bool platform_misfit = false;  // the platform model misfits (check_platform_model)
  bool profile_switched = false;  // the profile in use changed at the last control point
  bool profile_relearning = false;  // … and the profile is being learned afresh

  // ---------------------------------------------------------------- load / save
  void load(const InstallationCalibration& c) {
    if (c.magnet_revs > 0 && o.magnet_calibration) mag.load(c.magnet_angles.data(), c.magnet_revs);
    if (c.axial_scale_revs > 0 && o.axial_calibration && aware) {
      axial.load_scale(c.axial_scale, c.axial_scale_revs);
      corr.axial_scale = axial.scale();
      trk.set_axial_scale(axial.scale());
    }
    if (c.coupling_revs > 0 && o.coupling == CouplingMethod::joint) coupling.load(c.gyr_coupling, c.coupling_revs);
    static_assert(InstallationCalibration::profile_terms == RippleProfile::kParams - 1);
    if (c.profile_revs > 0 && o.ripple_phase) {
      RippleProfile::Coefficients k;
      k(0) = 1.0;
      for (std::size_t i = 0; i < InstallationCalibration::profile_terms; ++i)
        k(static_cast<Eigen::Index>(i + 1)) = c.rate_profile[i];
      ripple.load(k, c.profile_revs);  // false: refused, not in use
    }
    if (c.axial_acc_s > 0.0 && o.axial_acc && axial_acc.site_known() && aware) {
      axial_acc.load(c.axial_acc);
      corr.axial_acc = c.axial_acc;
      st.axial_acc_s = c.axial_acc_s;
      st.axial_acc_state = GravityFitState::estimated;
    }
    if (c.in_plane_scale_s > 0.0 && o.in_plane_scale && aware) {
      scale.load(c.in_plane_scale, c.in_plane_scale_s);
      corr.in_plane_scale = scale.scale();
    }
    if (c.g_sensitivity_s.maxCoeff() > 0.0 && o.g_sensitivity && aware) {
      gsens.load(c.g_sensitivity, c.g_sensitivity_s);
      corr.gyr_g = gsens.matrix();
    }
    saved_ = c;
    loaded = true;
  }

  InstallationCalibration installation() const {
    InstallationCalibration c;
    c.magnets = o.magnets;
    for (int k = 0; k < o.magnets && k < InstallationCalibration::max_magnets; ++k)
      c.magnet_angles[static_cast<std::size_t>(k)] = mag.angle(k);
    c.magnet_revs = o.magnet_calibration ? mag.revolutions() : 0;
    if (axial.scale_valid()) {
      c.axial_scale = axial.scale();
      c.axial_scale_revs = axial.scale_loaded() ? saved_.axial_scale_revs : (axial.done() ? axial.scale_revs() : 0);
    }
    if (coupling.valid()) {
      c.gyr_coupling = coupling.c();
      c.coupling_revs = coupling.revs();
    }
    if (ripple.valid()) {
      for (std::size_t i = 0; i < InstallationCalibration::profile_terms; ++i)
        c.rate_profile[i] = ripple.coefficients()(static_cast<Eigen::Index>(i + 1));
      c.profile_revs = ripple.revolutions();
    }
    if (const auto held = axial_acc.held()) {  // the tilted fit's, for the next start
      c.axial_acc = *held;
      c.axial_acc_s = st.axial_acc_s;
    } else if (st.axial_acc_state == GravityFitState::estimated) {
      c.axial_acc = corr.axial_acc;
      c.axial_acc_s = st.axial_acc_s;
    }
    if (scale.state() == GravityFitState::estimated) {
      c.in_plane_scale = scale.scale();
      c.in_plane_scale_s = scale.seconds();
    } else if (!(o.in_plane_scale && aware)) {  // not in use here: what the file had stays in it
      c.in_plane_scale = saved_.in_plane_scale;
      c.in_plane_scale_s = saved_.in_plane_scale_s;
    }
    if (gsens.state() == GSensitivityState::estimated) {
      c.g_sensitivity = gsens.estimate();
      c.g_sensitivity_s = gsens.term_seconds();
    } else {  // not in use here (turned off, `paper`): what the file had stays in it
      c.g_sensitivity = saved_.g_sensitivity;
      c.g_sensitivity_s = saved_.g_sensitivity_s;
    }
    return c;
  }

  // ---------------------------------------------------------------- events, state
  RmEvent make_event(double t, RmEventKind kind, RmCause cause = RmCause::none) const {
    RmEvent ev;
    ev.t = t;
    ev.kind = kind;
    ev.cause = cause;
    return ev;
  }
  void event(const RmEvent& ev) {
    RmEvent on_axis = ev;  // its times on the device's axis
    on_axis.t = device_seconds(ev.t);
    if (std::isfinite(ev.t0)) on_axis.t0 = device_seconds(ev.t0);
    if (std::isfinite(ev.t1)) on_axis.t1 = device_seconds(ev.t1);
    sink->on_event(on_axis);
  }
  void event(double t, RmEventKind kind, RmCause cause = RmCause::none) { event(make_event(t, kind, cause)); }

  void set_state(RmState s, double t, RmEventKind kind, RmCause cause = RmCause::none) {
    if (st.state == s) return;
    if (st.state == RmState::rotating) leave_rotating();
    st.state = s;
    event(t, kind, cause);
    update_quality(t);
  }
  void leave_rotating() {
    // Nothing held back: what the increment accumulated up to the last control point goes out.
    if (o.mode == RmMode::increment && out.pending()) out.emit_increment(seg_open ? trk.last_t() : out.t_out(), st.rev, *this);
    out.set_theta_hold(wrap_2pi(output_turn_valid() ? output_turn(buf.back()).theta : out.theta_hold()));
  }

  /// A calibration skipped for want of a lock (the platform turned at the start) and no
  /// standstill since: the output carries the axial gyro's turn-on bias. (Before the first
  /// lock nothing else updates the axial bias, so any update is a standstill's.)
  bool axial_bias_unknown() const { return axial.waiting_for_lock() && st.axial_bias_updates == 0; }

  /// rm_quality: good only while rotating with learned constants, no strong motion and a
  /// bias from a standing vehicle.
  void update_quality(double t) {
    RmCause why = RmCause::none;
    const bool needs_coupling = o.coupling == CouplingMethod::joint;
    const bool coupling_ok = !needs_coupling || coupling.confident();
    const bool axial_ok = (!o.axial_calibration || !aware || axial.done() || axial.scale_loaded() ||
                           !axial.bias_valid()) &&
                          !(aware && axial_bias_unknown());
    const bool profile_ok = !o.ripple_phase || ripple.valid();
    // What the learning still waits for (status installation.waiting_for).
    const bool index_unknown = o.index == IndexAcquisition::start && (st.state == RmState::lost || regaining);
    st.waiting_for = index_unknown            ? "the platform's next rest on magnet 0 (reed.index start: the index is unknown)"
                     : axial_bias_unknown()     ? "a rest of the platform, or a standing vehicle, for the axial gyro's bias"
                     : !coupling_ok             ? coupling.waiting_for()
                     : !axial_ok                ? "quiet standing revolutions for the axial scale"
                     : !profile_ok ? "standing revolutions for the platform's rate profile"
                                   : "";
    if (st.state != RmState::rotating) why = RmCause::not_rotating;
    else if (!coupling_ok || !axial_ok || !profile_ok) why = RmCause::constants_unlearned;
    else if (platform_misfit && aware) why = RmCause::platform_misfit;
    else if (vd.rough()) why = RmCause::strong_motion;
    else if (!tracker.standing_seen() && aware) why = RmCause::no_standstill;
    const bool good = why == RmCause::none;
    if (good == st.rm_good && (good || why == st.rm_quality_reason)) return;
    st.rm_good = good;
    st.rm_quality_reason = why;
    event(t, good ? RmEventKind::rm_good : RmEventKind::rm_degraded, why);
  }

  // Emit (OutputIntegrator's sink)
  void output(const Output& o_, double t, const IncrementExposure& x) override {
    ++st.counters.outputs;
    if (azimuth) azimuth->add(o_.dth, o_.dt, o_.rm, vd.state() == VehicleState::moving);
    Output with_var = o_;
    // A pass-through output while the platform may turn (spin-up, stalled, lost) holds the
    // platform's turn about z and the in-plane signal turned with it: not an error a
    // variance describes — unknown.
    // `paper` (Eq. 14) keeps the raw axial rate: its bias is the prior's.
    if (o_.rm || st.state == RmState::locked)
      variance.apply(with_var, t, x, corr.valid ? in_plane_ref : BiasReference{},
                     !aware && o_.rm ? BiasReference{} : axial_ref, axial_acc_ref);
    with_var.t_ns = add_seconds(epoch, t);
    sink->on_output(with_var);
  }

  // ---------------------------------------------------------------- samples
  void push_sample(const ImuSample& s) {
    const double t = since_epoch(s.t_ns);
    const auto cb = ic.condition(s, t, axial.bias(), st.counters);
    if (!cb) return;
    const BufferedSample& b = *cb;
    if (!buf.push(b) && seg_open && buf.front().t > seg_t0 && !seg_broken) {
      seg_broken = true;
      ++st.counters.buffer_overflows;
    }
    if (b.gap_before || b.clipped) seg_broken = true;
    if (!out.started()) out.start(t);
    if (ic.nominal_dt() > 0.0) vd.set_sample_interval(ic.nominal_dt());

    update_motion(s, t, b);
    while (auto c = deb.poll(b.t)) handle_closure(*c);  // once the buffer covers it (a mean sample holds at its mid-time)
    sync_debouncer_counters();
    check_stall(t);

    const double h = ic.last_interval();
    if (o.mode == RmMode::continuous) {
      const bool rm = st.state == RmState::rotating && output_turn_valid();
      out.continuous(buf.back(), h > 0.0 ? h : ic.nominal_dt(), ic.nominal_dt(), rm, output_turn(buf.back()), corr,
                     st.rev, *this);
    } else if (st.state != RmState::rotating && t - out.t_out() >= o.passthrough_period_s) {
      out.passthrough_until(buf, corr, t, st.rev, *this);
    }
    trim();
  }

  /// `continuous` takes the platform's angle from the platform model (PlatformAngle) once
  /// the profile is learned or the vehicle moves (then the gyro holds its turns too); from
  /// the axial gyro only while standing without a profile.
  bool use_platform_model() const {
    return o.ripple_phase && (ripple.valid() || vd.state() == VehicleState::moving);
  }
  PlatformTurn output_turn(const BufferedSample& s) const {
    if (use_platform_model()) {
      const PlatformAngle::Value v = platform.at(s.t, ripple);
      return PlatformTurn{v.theta, v.rate, 0.0};
    }
    return PlatformTurn{phase.extrapolate(s.angle), phase.rate(s.rate), phase.span_s()};
  }
  bool output_turn_valid() const { return use_platform_model() ? platform.valid() : phase.valid(); }

  void trim() {
    double keep = out.t_out();
    if (seg_open) keep = std::min(keep, seg_t0);
    // Keep the recent past for closures whose edges are still pending.
    keep = std::min(keep, ic.last_t() - 0.1 * o.max_rev_period_s);
    buf.drop_before(keep);
  }

  void update_motion(const ImuSample& s, double t, const BufferedSample& b) {
    switch (turn.update(t, s.gyr.z(), axial.locked_mean())) {
      case TurnDetector::Change::started: on_motion_start(t); break;
      case TurnDetector::Change::stopped: break;
      case TurnDetector::Change::none: break;
    }
    if (turn.turning()) return;
    if (turn.settled()) {
      vd.add_locked(s.acc, s.gyr);
      locked_gyr.add(t, s.gyr.head<2>());
      if (st.state == RmState::locked) {
        axial.add_locked(t, s.acc, s.gyr.z());
        ever_still = true;
        a_still = b.angle;
        rest_on_magnet = deb.closed();
      }
    }
    const RmState cur = st.state;
    // A `start` engine that lost its tracking waits for the platform's next rest (magnet 0).
    const bool waits_for_rest = cur == RmState::lost && o.index == IndexAcquisition::start;
    if ((cur == RmState::spinup || cur == RmState::stalled || cur == RmState::rotating || waits_for_rest) &&
        t - turn.still_since() >= o.stop_s) {
      regaining = regaining || waits_for_rest;
      set_state(RmState::locked, t, RmEventKind::rotation_stopped);
    }
  }

  void on_motion_start(double t) {
    // The lock just ended: its in-plane gyro mean is the coupling's reference, unless the
    // vehicle was last seen moving (the mean would hold its turns).
    if (aware && locked_gyr.n > 0.0 && vd.state() != VehicleState::moving)
      coupling.set_lock(locked_gyr.sum / locked_gyr.n, locked_gyr.seconds(), t);
    locked_gyr.clear();
    if (st.state != RmState::locked) return;
    if (!ever_moved || axial.waiting_for_lock()) {  // the first motion, or the first after a lock
      const bool first = !ever_moved;
      ever_moved = true;
      if (axial.freeze_bias(t)) {
        corr.axial_bias = axial.bias();
        if (zupt_uncalibrated) {  // the standstills' whole-bias estimate gives way to the lock's
          zupt.reset();
          stillness.interrupt();  // its revolutions so far were integrated without a start-up bias
          zupt_uncalibrated = false;
        }
        axial_ref = BiasReference{true, std::min(axial.locked_seconds(), o.axial_bias_window_s),
                                  t - o.axial_bias_margin_s, earth_absorbed_var()};
        if (axial.earth_kept() && o.latitude_deg && o.axis_azimuth_deg)
          azimuth.emplace(rad_from_deg(*o.latitude_deg), rad_from_deg(*o.axis_azimuth_deg));
        RmEvent ev = make_event(t, RmEventKind::axial_bias_estimated);
        ev.value = axial.bias();
        ev.seconds = axial.locked_seconds();
        ev.earth_kept = axial.earth_kept();
        event(ev);
      } else if (o.axial_calibration && first) {
        event(t, RmEventKind::axial_calibration_skipped, RmCause::too_little_locked);
      }
    }
    // `start`: the platform rests at magnet 0 before it turns. After a lost tracking it is
    // anchored again at the next rest (check_stop) if the reed is closed there: a rest
    // between magnets (a stall, a rate change to 0) is no magnet. The first rest cannot be
    // asked (a reed source reports edges, not the state it starts in).
    if (o.index == IndexAcquisition::start && !st.index_acquired) {
      if (!ever_still || (regaining && !rest_on_magnet)) {  // turning at the start, off a magnet, or off again before it settled
        set_state(RmState::lost, t, RmEventKind::tracking_lost, RmCause::index_unknown);
        ++st.counters.tracking_lost;
        return;
      }
      trk.start_from_rest(a_still);
      out.set_theta_hold(0.0);
      st.index_acquired = true;
      if (regaining) event(t, RmEventKind::tracking_regained, RmCause::from_rest);
    }
    regaining = false;
    set_state(RmState::spinup, t, RmEventKind::rotation_started);
  }

  void check_stall(double t) {
    if (st.state != RmState::rotating && st.state != RmState::spinup) return;
    if (!trk.has_control_point() || last_rate_est <= 0.0) return;
    const double since = t - trk.last_t();
    const double g = std::abs(ic.cum() - trk.last_angle()) / (1.0 + axial.scale());
    const double t_int = spacing / last_rate_est;
    const bool stuck = since > o.stall_factor * t_int && g < spacing * (1.0 + o.index_tolerance);
    const bool silent = g > two_pi + spacing;
    if (stuck || silent)
      set_state(RmState::stalled, t, RmEventKind::rotation_stalled,
                stuck ? RmCause::no_control_point : RmCause::no_closure);
  }

  // ---------------------------------------------------------------- edges, closures
  void push_edge(const ReedEdge& e) {
    ++st.counters.edges;
    const double t = since_epoch(e.t_ns);
    if (t < last_edge_t || (ic.have() && t < ic.last_t())) {
      ++st.counters.edges_out_of_order;
      return;
    }
    last_edge_t = t;
    deb.push(e, t);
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
    // While the vehicle moves it is found along the rate profile once the magnet is known
    // (closure_centre_time).
    const double a_close = buf.angle_at(c.t_close), a_open = buf.angle_at(c.t_open);
    ClosureObservation obs;
    obs.angle = 0.5 * (a_close + a_open);
    obs.t = buf.time_at_angle(obs.angle, c.t_close, c.t_open);
    obs.width = std::abs(a_open - a_close);
    const bool was_acquired = trk.acquired();
    const TrackDecision d = trk.on_closure(obs);
    const bool placed = d.kind != TrackDecision::Kind::waiting && d.kind != TrackDecision::Kind::spurious &&
                        d.kind != TrackDecision::Kind::lost;
    if (const double t = placed ? closure_centre_time(c, obs, d.magnet, w0 > 0.0) : obs.t; t != obs.t) {
      obs.t = t;
      obs.angle = buf.angle_at(t);  // the gyro's angle there: the phase's anchor
    }
    switch (d.kind) {
      case TrackDecision::Kind::waiting: return;
      case TrackDecision::Kind::spurious: ++st.counters.closures_spurious; return;
      case TrackDecision::Kind::lost: enter_lost(obs.t); return;
      case TrackDecision::Kind::reacquired:
        ++st.counters.tracking_lost;
        event(obs.t, RmEventKind::tracking_lost, RmCause::index_wrong_magnet);
        restart_windows();
        seg_open = false;
        event(obs.t, RmEventKind::tracking_regained, RmCause::index_corrected);
        if (st.state == RmState::rotating)
          set_state(RmState::spinup, obs.t, RmEventKind::rm_inactive, RmCause::index_corrected);
        break;
      case TrackDecision::Kind::acquired:
        if (st.state == RmState::lost) {
          event(obs.t, RmEventKind::tracking_regained, RmCause::index_found);
          st.state = RmState::spinup;
        } else {
          RmEvent ev = make_event(obs.t, RmEventKind::index_acquired, was_acquired ? RmCause::from_rest : RmCause::from_wide);
          ev.magnet = d.magnet;
          event(ev);
        }
        st.index_acquired = true;
        break;
      case TrackDecision::Kind::accepted: break;
    }
    on_control_point(d, obs);
  }

  /// While the vehicle moves the gyro's angle is not the platform's: the body's angular
  /// acceleration about the axis (a road's roll or pitch at 0.3–2 Hz, ≈ 0.5 rad/s²) moves
  /// the gyro-angle midpoint by α·h²/(2ω²) as a ramp does, and the platform model misfitted
  /// the control points by 0.03–0.05° on a rough road (0.001–0.004° standing). The motor
  /// holds its rate relative to the body, so the centre is then found in time along the
  /// learned rate profile: t_close + D·(G(m) − G(m − h))/(G(m + h) − G(m − h)) at the
  /// magnet's angle m (≈ the time midpoint + Ω·r'(m)·D²/8). The plain time midpoint would
  /// carry the platform's own ripple acceleration (up to 0.015° per magnet at a few % of
  /// ripple and 5° half-widths), against magnet angles learned standing from the gyro.
  double closure_centre_time(const Closure& c, const ClosureObservation& obs, int magnet, bool forward) const {
    if (!o.ripple_phase || !ripple.valid() || vd.state() != VehicleState::moving) return obs.t;
    const double h = 0.5 * obs.width * (forward ? 1.0 : -1.0);
    return c.t_close + (c.t_open - c.t_close) * ripple.centre_fraction(mag.angle(magnet), h);
  }

  void restart_windows() {
    bias.reset();
    mag.restart();
  }

  void enter_lost(double t) {
    ever_still = false;  // the rest seen before is no anchor now
    ++st.counters.tracking_lost;
    set_state(RmState::lost, t, RmEventKind::tracking_lost, RmCause::closures_misfit);
    restart_windows();
    seg_open = false;
    phase.invalidate();
    platform.invalidate();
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
    // θ̂ as the outputs took it up to here (before the profile may be rebuilt below).
    const double theta_before =
        platform.valid() ? platform.at(obs.t, ripple).theta : std::numeric_limits<double>::quiet_NaN();
    if (d.steps > 1 || d.steps < -1) st.counters.closures_missed += static_cast<std::uint64_t>(std::abs(d.steps) - 1);
    const std::int64_t p1 = trk.position();
    const std::int64_t p0 = seg_open ? seg_p0 : p1 - d.steps;
    st.rev += static_cast<std::uint64_t>(std::abs(floor_div(p1, o.magnets) - floor_div(p0, o.magnets)));
    const bool segment_ok = seg_open && !d.first && d.steps != 0 && close_segment(d, obs, p0, p1);
    // Calibrations that work on whole revolutions: only from revolutions of a standing
    // vehicle (the body's turns would enter the gyro angles). After motion, not merely a
    // quiet segment but the standstill confirmed: the last seconds of a braking can look
    // quiet segment by segment, and with the axis along the vehicle's lateral axis their
    // pitch is a turn about the axis — it moved the magnet angles by 0.01–0.02° (in-plane acc
    // error g·0.01° = 0.17 mg) before the confirmation was required here. At the start
    // (state unknown) quiet segments count, so the spin-up's revolutions are used.
    const bool still_ok = segment_ok && (!aware ||
                                         (vd.last_quiet() && vd.state() != VehicleState::moving));
    revolution_calibrations(p1, obs, still_ok);
    // The new anchor.
    seg_open = true;
    seg_broken = false;
    seg_t0 = obs.t;
    seg_a0 = obs.angle;
    seg_p0 = p1;
    seg_alpha0 = mag.angle(d.magnet);
    phase.anchor(seg_alpha0, obs.angle);
    if (!segment_ok && d.first) phase.set_scale(1.0 / (1.0 + axial.scale()), axial.scale_t1() - axial.scale_t0());
    platform.on_control_point(obs.t, seg_alpha0, d.first ? 0.0 : d.known, segment_ok, theta_before, ripple);
    check_platform_model(obs.t);
    st.magnet = d.magnet;
    st.last_cp_t = device_seconds(obs.t);
    st.direction = trk.direction();
  }

  /// The segment from the last control point to this one: processed; true when usable.
  bool close_segment(const TrackDecision& d, const ClosureObservation& obs, std::int64_t p0, std::int64_t p1) {
    const Segment s = closed_segment(d, obs, p0, p1);
    if (last_dir != 0 && s.direction != last_dir) on_direction_change(obs.t, s.direction);
    last_dir = s.direction;
    process_segment(s);
    return s.usable;
  }

  /// The open segment closed by the control point (d, obs) at position p1.
  Segment closed_segment(const TrackDecision& d, const ClosureObservation& obs, std::int64_t p0, std::int64_t p1) const {
    Segment s;
    s.phase = PhaseSegment{seg_t0, obs.t, seg_a0, obs.angle, seg_alpha0, d.known};
    s.p0 = p0;
    s.p1 = p1;
    s.magnet = d.magnet;
    s.direction = d.known > 0 ? 1 : -1;
    // Two control points at one time (device times rounded that coarse) make no segment:
    // its rate would be infinite.
    s.usable = !seg_broken && (obs.angle - seg_a0) * d.known > 0.0 && buf.front().t <= seg_t0 && obs.t > seg_t0 &&
               (last_dir == 0 || s.direction == last_dir);
    s.i0 = buf.upper_index(seg_t0);
    s.i1 = buf.upper_index(obs.t);
    return s;
  }

  void on_direction_change(double t, int dir) {
    restart_windows();
    RmEvent ev = make_event(t, RmEventKind::direction_changed);
    ev.direction = dir;
    event(ev);
    if (st.state == RmState::rotating) set_state(RmState::spinup, t, RmEventKind::rm_inactive, RmCause::direction_changed);
  }

  /// The magnet angles and the axial scale, from whole revolutions of a standing vehicle.
  void revolution_calibrations(std::int64_t p1, const ClosureObservation& obs, bool still_ok) {
    if (mag.on_control_point(p1, obs.angle, still_ok)) {
      // The vehicle detector's per-slot references hold the segments' means at the old
      // angles: a change that moves gravity in-plane by a tenth of still_force_m_s2 restarts them.
      if (mag.last_move() * standard_gravity > 0.1 * o.still_force_m_s2) vd.magnets_changed();
      if (!magnets_event_sent) {
        magnets_event_sent = true;
        RmEvent ev = make_event(obs.t, RmEventKind::magnets_calibrated);
        ev.revs = mag.revolutions();
        event(ev);
      }
    }
    if (axial.on_control_point(p1, o.magnets, obs.t, obs.angle, still_ok)) {
      // A new scale: the bias that goes with it is the locked one (the scale's formula
      // uses it); standstill updates made with an earlier (saved) scale start over.
      if (corr.axial_bias != axial.bias()) {
        corr.axial_bias = axial.bias();
        zupt.reset();
        stillness.interrupt();
      }
      corr.axial_scale = axial.scale();
      // At the calibration rate the axial error is the drift since the scale's revolutions
      // (AxialCalibration): they are the estimate's window.
      axial_ref = BiasReference{true, axial.scale_t1() - axial.scale_t0(), axial.scale_t1(), earth_absorbed_var()};
      trk.set_axial_scale(axial.scale());
    }
    if (axial.done() && axial.scale_valid() && !axial_event_sent && !axial.scale_loaded()) {
      axial_event_sent = true;
      RmEvent ev = make_event(obs.t, RmEventKind::axial_calibrated);
      ev.value = axial.bias();
      ev.value2 = axial.scale();
      ev.revs = axial.scale_revs();
      ev.t0 = axial.scale_t0();
      ev.t1 = axial.scale_t1();
      event(ev);
      update_quality(obs.t);
    }
  }

  /// A new rate profile: saved with the installation; the first one is an event.
  void on_profile(double t, bool first) {
    // A first profile or a relearned one replaces the model in use; a refinement (one more
    // revolution) hardly moves it.
    profile_switched = first || profile_relearning;
    if (profile_relearning || first) {
      profile_relearning = false;
      platform.restart_check();  // a new profile is judged on its own control points
      platform_misfit = false;
    }
    if (!first) return;
    RmEvent ev = make_event(t, RmEventKind::profile_learned);
    ev.revs = ripple.revolutions();
    ev.value = ripple.coefficients().tail<RippleProfile::kParams - 1>().norm() / std::sqrt(2.0);  // rms of r − 1
    event(ev);
    update_quality(t);
  }

  /// The platform model's check at each control point (PlatformAngle::misfit_rad): a model
  /// that no longer predicts the control points (the rotator changed speed faster than a
  /// revolution's mean follows, or the profile is not this platform's) degrades rm_quality;
  /// standing, and with the rotator at a steady speed over the revolution the check covers,
  /// the profile is learned afresh (a speed change, the spin-up's included, misfits every
  /// profile: it says nothing of this one's).
  void check_platform_model(double t) {
    const double limit = platform_misfit ? 0.5 * o.platform_misfit_rad : o.platform_misfit_rad;  // hysteresis
    const bool misfit = platform.checks() >= static_cast<std::size_t>(o.magnets) && platform.misfit_rad() > limit;
    if (misfit && !profile_relearning && vd.state() == VehicleState::standing &&
        platform.steady_points() >= o.magnets) {
      ripple.relearn();
      profile_relearning = true;
    }
    if (misfit != platform_misfit) {
      platform_misfit = misfit;
      update_quality(t);
    }
  }

  /// The vehicle-dynamics figures of a closed segment (body frame, with the correction
  /// known before it) and its harmonic sums, in one pass sharing each sample's cos/sin θ.
  SegmentMotion segment_pass(const PhaseSegment& seg, std::size_t i0, std::size_t i1, bool motion, HarmonicSums& hs) {
    SegmentMotionSum sum;
    // The ripple profile learns from the gyro phase (kept only if the segment was standing),
    // w/Ω with Ω the last revolution's mean rate by its control points (exact whatever the
    // ripple; the bias window's period is not: its windows need not be whole turns), once
    // the magnet angles are known (nominal ones put their error into θ).
    // Only while the rotator holds its speed: over a speed change (and the revolution after
    // it, whose rate still holds the change) w/Ω follows the time, not θ, and the profile's
    // harmonics would take the ramp for ripple (PlatformAngle::rate_steady: at the control
    // point that opened the segment the revolution's rate moved by at most 0.5 %; a change
    // that starts inside this segment is caught from the next one).
    const double omega = platform.revolution_rate();
    const bool learn = motion && omega != 0.0 && platform.rate_steady() && ripple.learning() &&
                       (!o.magnet_calibration || mag.revolutions() >= 1);
    for (std::size_t i = i0; i < i1; ++i) {
      const BufferedSample& s = buf[i];
      const double th = PhaseModel::theta(seg, s.angle);
      const double c = std::cos(th), sn = std::sin(th);
      hs.add_cs(c, sn, s.rate, s.acc, s.gyr.head<2>());
      if (!motion) continue;
      if (learn) ripple.add(th, s.rate / omega);
      Eigen::Vector3d a, g;
      corr.apply(s, a, g);
      const auto rot = [c, sn](const Eigen::Vector3d& v) {
        return Eigen::Vector3d(c * v.x() - sn * v.y(), sn * v.x() + c * v.y(), v.z());
      };
      sum.add(rot(a), rot(g));
    }
    SegmentMotion m = sum.result();
    m.has_means = corr.valid;
    m.has_axial = corr.valid && (axial.done() || axial.scale_loaded());
    m.magnets_known = o.magnet_calibration && mag.revolutions() >= 2;
    m.gyr_mean.z() -= seg.delta / seg.duration();
    return m;
  }

  void on_vehicle(double t) {
    const VehicleState v = vd.state();
    if (v == VehicleState::moving) {
      zupt_event_sent = false;
      zupt_standing_s = 0.0;
      event(t, RmEventKind::vehicle_moving);
    } else if (v == VehicleState::standing) {
      zupt_standing_s = 0.0;
      zupt_stop_start_bias = corr.axial_bias;
      event(t, RmEventKind::vehicle_standing);
    }
  }

  /// The Earth's rate along the axis, taken into the axial bias unless the site tells it
  /// (AxialCalibration): its component along an axis of unknown direction is uniform in
  /// [−ω_ie, ω_ie], variance ω_ie²/3.
  double earth_absorbed_var() const { return axial.earth_kept() ? 0.0 : earth_rate * earth_rate / 3.0; }

  /// The axial bias followed across standstills (AxialZupt) from each segment after the
  /// start-up axial calibration (which the standing revolutions would otherwise disturb):
  /// time passes on every segment, a standing one also measures.
  void axial_standstill(const Segment& s) {
    const PhaseSegment& seg = s.phase;
    const double t = s.t1();
    if (!o.axial_zupt) return;
    // No lock before the first turn (a daemon started while the platform turns): until a
    // rest gives the start-up bias, the standing revolutions take the whole turn-on bias.
    const bool uncalibrated = axial.waiting_for_lock();
    if (!uncalibrated && !axial.bias_valid()) return;
    if (!uncalibrated && !(axial.done() || axial.scale_loaded())) return;
    if (uncalibrated && !zupt_uncalibrated) {
      zupt.reset(o.gyro_bias_spread);
      zupt_uncalibrated = true;
    }
    zupt.predict(t);
    if (vd.state() != VehicleState::standing) {
      stillness.interrupt();
    } else {
      const double one_s = 1.0 + corr.axial_scale;
      // The buffer integrates ω_z − (start-up bias): beyond the platform's known angle and
      // the Earth's kept rate, the mean is bias left over (as the raw gyro: ω' = (ω − b)/(1 + s)).
      if (const auto rev = stillness.add((seg.a1 - seg.a0) - seg.delta * one_s, seg.t0, seg.t1)) {
        // The Earth's part where the axis points now (AxisAzimuth), else the start's.
        const double earth = azimuth && azimuth->valid() ? azimuth->earth_rate() : axial.earth_rate();
        if (zupt.update(rev->rate - earth * one_s, rev->duration)) {
          zupt_standing_s += rev->duration;
          ++st.axial_bias_updates;
          axial_ref = BiasReference{true, zupt.equivalent_window_s(), t, earth_absorbed_var(), zupt.variance()};
        }
      }
    }
    corr.axial_bias = axial.bias() + zupt.correction();
    if (vd.state() == VehicleState::standing && !zupt_event_sent && zupt_standing_s >= 5.0) {
      zupt_event_sent = true;
      RmEvent ev = make_event(t, RmEventKind::axial_bias_updated);
      ev.value = corr.axial_bias;
      ev.value2 = corr.axial_bias - zupt_stop_start_bias;
      ev.seconds = zupt_standing_s;
      event(ev);
    }
  }

  /// The axial accelerometer against normal gravity from a quiet standing segment
  /// (AxialAccelerometer; its body-frame mean is already corrected by the estimate).
  void axial_acc_standstill(const SegmentMotion& m, double duration, double t) {
    if (!o.axial_acc || !aware || !axial_acc.site_known() || !m.has_means) return;
    const bool was_held = axial_acc.held().has_value();
    const auto change =
        axial_acc.add(m.acc_mean, duration, st.axial_acc_state == GravityFitState::estimated, t, corr.in_plane_scale);
    if (!axial_acc.observable()) {
      if (st.axial_acc_state != GravityFitState::estimated && st.axial_acc_state != GravityFitState::held)
        st.axial_acc_state = GravityFitState::unobservable;
      return;
    }
    if (change) {
      corr.axial_acc = axial_acc.value();
      vd.rebase_force(Eigen::Vector3d::Ones(), Eigen::Vector3d(0.0, 0.0, -*change));
      if (st.axial_acc_state != GravityFitState::estimated) {
        RmEvent ev = make_event(t, RmEventKind::axial_acc_estimated);
        ev.value = corr.axial_acc;
        ev.seconds = axial_acc.seconds();
        if (axial_acc.tilted()) ev.value2 = axial_acc.tilted_fit().axial_sigma();
        event(ev);
      }
      st.axial_acc_s = axial_acc.seconds();
      st.axial_acc_state = GravityFitState::estimated;
      axial_acc_ref = BiasReference{true, axial_acc.reference_seconds(), t};
    } else if (const auto held = axial_acc.held()) {
      // Kept for the next start (calibration.json); this run's outputs keep their correction.
      if (!was_held) {
        RmEvent ev = make_event(t, RmEventKind::axial_acc_estimated, RmCause::for_next_start);
        ev.value = *held;
        ev.value2 = axial_acc.tilted_fit().axial_sigma();
        ev.seconds = axial_acc.seconds();
        event(ev);
      }
      st.axial_acc_s = axial_acc.seconds();
      if (st.axial_acc_state != GravityFitState::estimated) st.axial_acc_state = GravityFitState::held;
    } else if (st.axial_acc_state != GravityFitState::estimated && st.axial_acc_state != GravityFitState::held) {
      st.axial_acc_state = GravityFitState::learning;
    }
  }

  /// The in-plane accelerometers' common scale from a quiet standing segment (InPlaneScale;
  /// its body-frame mean is already corrected by the estimate).
  void in_plane_scale_standstill(const SegmentMotion& m, double duration, double t) {
    if (!o.in_plane_scale || !aware || !m.has_means) return;
    const bool before = scale.state() == GravityFitState::estimated;
    if (!scale.add(m.acc_mean, duration, corr.axial_acc)) return;
    const double k = (1.0 + corr.in_plane_scale) / (1.0 + scale.scale());
    vd.rebase_force(Eigen::Vector3d(k, k, 1.0), Eigen::Vector3d::Zero());
    corr.in_plane_scale = scale.scale();
    if (!before) {
      RmEvent ev = make_event(t, RmEventKind::in_plane_scale_estimated);
      ev.value = scale.scale();
      ev.seconds = scale.seconds();
      event(ev);
    }
  }

  /// The in-plane gyros' g-sensitivity from a quiet standing segment (GyroGSensitivity): the
  /// segment's mean rate as read, i.e. with this segment's correction added back.
  void g_sensitivity_standstill(const SegmentMotion& m, double duration, double t) {
    if (!o.g_sensitivity || !aware || !m.has_means) return;
    Eigen::Vector3d gyr = m.gyr_mean;
    gyr.head<2>() += corr.gyr_g * m.acc_mean.head<2>();
    const auto az = azimuth && azimuth->valid() ? std::optional<double>(azimuth->azimuth()) : std::nullopt;
    const bool before = gsens.state() == GSensitivityState::estimated;
    if (!gsens.add(gyr, m.acc_mean, duration, az)) return;
    corr.gyr_g = gsens.matrix();
    if (!before && gsens.state() == GSensitivityState::estimated) {
      RmEvent ev = make_event(t, RmEventKind::g_sensitivity_estimated);
      ev.value = gsens.estimate().x();
      ev.value2 = gsens.estimate().y();
      ev.seconds = gsens.seconds();
      event(ev);
    }
  }

  void process_segment(const Segment& s) {
    // The segment after a new profile holds the switch's own fade (PlatformAngle: the old
    // model's error at the control point, taken out over half a segment): a one-off, not a
    // measure of the outputs to come, whose variance it would inflate for several segments.
    const bool after_profile_switch = profile_switched;
    profile_switched = false;
    HarmonicSums hs;
    if (s.usable) segment_vehicle(s, hs);
    // While the vehicle moves the outputs take θ from the platform's own rate (ripple model).
    PhaseSegment seg = s.phase;
    if (o.ripple_phase && ripple.valid() && vd.state() == VehicleState::moving) seg.ripple = &ripple;
    // What this segment's `continuous` outputs erred by (their variances; before the phase
    // and the correction move on).
    if (o.mode == RmMode::continuous && s.usable && st.state == RmState::rotating && output_turn_valid() &&
        !after_profile_switch) {
      // Against the segment's own phase: the gyro's while standing, the profile's with the
      // segment's known turn while moving (the gyro holds the vehicle's turns).
      PhaseSegment ref = seg;
      if (vd.state() == VehicleState::moving) ref.ripple = &ripple;
      out.measure_continuous(buf, corr, ref, [this](const BufferedSample& b) { return output_turn(b); });
    }
    const std::uint64_t seg_id = bias.add_segment(hs, s.phase.delta, s.duration(), s.usable);
    if (s.duration() > 0.0) {
      phase.set_scale(s.phase.scale(), s.duration());
      st.rate_rad_s = s.rate();
      last_rate_est = std::abs(st.rate_rad_s);
    }
    if (const auto sol = bias.solve()) on_bias_solution(*sol, seg_id, s.t1());
    if (s.usable) axial_standstill(s);
    segment_outputs(s, seg);
    update_quality(s.t1());
  }

  /// What the vehicle does over a usable segment (judged with the correction from before
  /// it), and what its standstills teach; the segment's harmonic sums on the way.
  void segment_vehicle(const Segment& s, HarmonicSums& hs) {
    const bool motion = aware;
    SegmentMotion m = segment_pass(s.phase, s.i0, s.i1, motion, hs);
    if (!motion) return;
    m.slot = s.magnet;
    if (vd.on_segment(m)) on_vehicle(s.t1());
    if (vd.last_quiet() && vd.state() == VehicleState::standing) {
      if (azimuth && m.has_means) azimuth->set_vertical(m.acc_mean);
      axial_acc_standstill(m, s.duration(), s.t1());
      in_plane_scale_standstill(m, s.duration(), s.t1());
      g_sensitivity_standstill(m, s.duration(), s.t1());
      const int before = ripple.revolutions();
      ripple.commit_segment(o.magnets);
      if (ripple.revolutions() != before) on_profile(s.t1(), before == 0);
    } else {
      if (vd.state() == VehicleState::standing) {
        scale.interrupt();
        axial_acc.interrupt();
      } else {
        scale.end_standstill();
        axial_acc.end_standstill();
      }
      ripple.drop_segment();
    }
  }

  /// A revolution's bias solution: the in-plane correction it gives.
  void on_bias_solution(const BiasSolution& sol, std::uint64_t seg_id, double t) {
    // The axial rate's variance over the revolution beyond the white noise (N²·f_s).
    const double fs = ic.nominal_dt() > 0.0 ? 1.0 / ic.nominal_dt() : 0.0;
    rate_scatter = std::max(0.0, sol.ref_a - sol.ref_g * sol.ref_g - o.gyro_noise_density * o.gyro_noise_density * fs);
    // The window is all standing when the quiet run covers its segments.
    const std::uint64_t len = sol.last_seg - sol.first_seg + 1;
    const bool standing = !aware ||
                          (static_cast<std::uint64_t>(vd.quiet_run()) >= len && sol.last_seg == seg_id);
    Eigen::Vector2d gc = Eigen::Vector2d::Zero(), ac = Eigen::Vector2d::Zero();
    couplings(sol, standing, t, gc, ac);  // `paper`: none, no lever arm (effective())
    if (!aware) {
      // The seed's Eq. 12: this revolution's mean, nothing carried over.
      corr.gyr_b0 = sol.gyr_b3;
      corr.acc_b0 = sol.acc_b3;
      corr.acc_axial_ref = sol.acc_z_b3;
      in_plane_ref = BiasReference{true, sol.period, t};
    } else {
      // The tracker's mean of n overlapping windows, one a control point, spans one
      // revolution plus n − 1 spacings (held while the vehicle moves: the reference ages).
      if (tracker.add(sol, standing))
        in_plane_ref = BiasReference{true, sol.period * (1.0 + (tracker.windows() - 1.0) / o.magnets), t};
      corr.gyr_b0 = tracker.gyr_b0(gc);
      corr.acc_b0 = tracker.acc_b0(ac);
      corr.acc_axial_ref = tracker.acc_axial();
    }
    corr.gyr_c = gc;
    corr.acc_c = ac;
    corr.valid = true;
    // The status reports the bias at the window's mean rate (what the sensor shows while
    // turning): correction_status.
    st.period_s = sol.period;
    st.bias_rate_gyr = sol.ref_g;
    st.bias_rate_acc = std::sqrt(std::max(0.0, sol.ref_a));
  }

  /// The rate couplings (gyro gc, accelerometer ac) the configured method gives now.
  void couplings(const BiasSolution& sol, bool standing, double t, Eigen::Vector2d& gc, Eigen::Vector2d& ac) {
    // A known lever arm r: the centripetal −ω_z²·r removed per sample (acc_c·w², c = −r).
    ac = -o.lever_arm_m;
    switch (o.coupling) {
      case CouplingMethod::joint:
        if (standing && coupling.add_standing_window(sol, t)) {
          if (!coupling_event_sent && coupling.confident()) {
            coupling_event_sent = true;
            RmEvent ev = make_event(t, RmEventKind::coupling_learned, coupling.source());
            ev.value = coupling.c().x();
            ev.value2 = coupling.c().y();
            ev.revs = coupling.revs();
            event(ev);
          }
        }
        if (coupling.valid()) gc = coupling.c();
        break;
      case CouplingMethod::axis:
        gc = sol.gyr_c_axis;
        ac = sol.acc_c_axis;
        break;
      case CouplingMethod::none: break;
    }
  }

  /// The segment's outputs (`increment`, `paper`), and RM's activation once a revolution's
  /// bias solution exists. `seen`: the segment's phase as the outputs take it (the
  /// profile's while the vehicle moves).
  void segment_outputs(const Segment& s, const PhaseSegment& seen) {
    const bool rotating = st.state == RmState::rotating;
    const double t = s.t1();
    if (rotating && o.mode == RmMode::increment) {
      out.add_segment(buf, corr, seen, s.magnet);
      if (crosses_used(s.p0, s.p1)) out.emit_increment(t, st.rev, *this);
    } else if (rotating && o.mode == RmMode::paper) {
      out.add_segment(buf, corr, seen, s.magnet);  // the held sample's yardstick (its variance)
      if (is_used(s.p1) && corr.valid)
        out.emit_paper(buf, corr, t, s.magnet, s.direction, st.period_s, rate_scatter, st.rev, *this);
    }
    if ((st.state == RmState::spinup || st.state == RmState::stalled) && corr.valid && s.usable &&
        bias.window_complete()) {
      out.activate(buf, corr, t, st.rev, *this);
      // The platform model is judged from here: the spin-up's (or the restart's) own
      // prediction errors are the ramp's, not the model's.
      platform.restart_check();
      platform_misfit = false;
      set_state(RmState::rotating, t, RmEventKind::rm_active);
    } else if (st.state == RmState::stalled) {
      set_state(RmState::spinup, t, RmEventKind::rotation_resumed);
    }
  }

  // ---------------------------------------------------------------- status
  /// The status: the engine's own state (EngineState) and what the components hold.
  RmStatus status() const {
    RmStatus s;
    s.state = st.state;
    s.rev = st.rev;
    s.period_s = st.period_s;
    s.rate_rad_s = st.rate_rad_s;
    s.index_acquired = st.index_acquired;
    s.magnet = st.magnet;
    s.direction = st.direction;
    s.last_cp_t = st.last_cp_t;
    s.rm_good = st.rm_good;
    s.rm_quality_reason = st.rm_quality_reason;
    s.waiting_for = st.waiting_for;
    s.counters = st.counters;
    s.vehicle = vd.state();
    s.motion_ratio = vd.last_ratio();
    correction_status(s);
    installation_status(s);
    return s;
  }

  /// The correction applied (Correction) and its axial calibrations.
  void correction_status(RmStatus& s) const {
    s.bias_valid = corr.valid;
    s.gyr_bias = corr.gyr_correction(st.bias_rate_gyr);
    s.acc_bias = corr.acc_correction(st.bias_rate_acc);
    s.gyr_coupling = corr.gyr_c;
    s.acc_coupling = corr.acc_c;
    s.axial_bias_valid = axial.bias_valid();
    s.axial_bias = corr.axial_bias;
    s.axial_scale_valid = axial.scale_valid();
    s.axial_scale = axial.scale();
    s.axis_vertical = axial.vertical();
    s.earth_rate_kept = axial.earth_kept();
    s.axial_bias_updates = st.axial_bias_updates;
    s.axial_acc_state = st.axial_acc_state;
    s.g_sensitivity_state = o.g_sensitivity && aware ? gsens.state() : GSensitivityState::off;
    s.g_sensitivity = gsens.state() == GSensitivityState::estimated ? gsens.estimate() : Eigen::Vector2d::Zero();
    s.g_sensitivity_a_known = gsens.term_seconds().y() > 0.0;
    s.g_sensitivity_s = gsens.seconds();
    s.refused_axial_gyro = stillness.refused() + zupt.rejected();
    s.refused_axial_acc = axial_acc.rejected();
    s.refused_in_plane_scale = scale.rejected();
    s.refused_g_sensitivity = gsens.rejected();
    s.axial_acc = corr.axial_acc;
    s.axial_acc_s = st.axial_acc_s;
    if (const auto held = axial_acc.held()) s.axial_acc_next_start = *held;
    s.in_plane_scale_state = o.in_plane_scale && aware ? scale.state() : GravityFitState::no_site;
    s.in_plane_scale = scale.scale();
    s.in_plane_scale_s = scale.seconds();
  }

  /// The installation's constants, learned or loaded.
  void installation_status(RmStatus& s) const {
    s.magnets = o.magnets;
    static_assert(MagnetCalibration::kMax == RmStatus::max_magnets);
    s.magnet_angles = mag.angles();
    s.magnet_revs = mag.revolutions();
    s.coupling_valid = coupling.valid();
    s.coupling_source = coupling.source();
    s.coupling_revs = coupling.revs();
    s.calibration_loaded = loaded;
    s.profile_valid = ripple.valid();
    s.profile_revs = ripple.revolutions();
    s.platform_misfit_rad = platform.misfit_rad();
  }

  void finish() {
    deb.flush();
    while (auto c = deb.poll(std::numeric_limits<double>::infinity())) handle_closure(*c);
    sync_debouncer_counters();
    if (!ic.have() || o.mode == RmMode::continuous) return;
    if (st.state == RmState::rotating) {
      if (o.mode == RmMode::increment && out.pending()) out.emit_increment(trk.last_t(), st.rev, *this);
      if (output_turn_valid()) {
        // After the last control point the platform still turns: the tail at its angle.
        const auto theta_at = [this](double t) {
          return use_platform_model() ? platform.at(t, ripple).theta : phase.extrapolate(buf.angle_at(t));
        };
        out.passthrough_turning(buf, corr, ic.last_t(), st.rev, theta_at, *this);
        out.set_theta_hold(wrap_2pi(theta_at(ic.last_t())));
        return;
      }
    }
    out.passthrough_until(buf, corr, ic.last_t(), st.rev, *this);
  }
};

RmEngine::RmEngine(const RmOptions& options, RmSink& sink, const InstallationCalibration* saved)
    : impl_(std::make_unique<Impl>(options, sink, saved)) {}
RmEngine::~RmEngine() = default;

void RmEngine::push_sample(const ImuSample& s) { impl_->push_sample(s); }
void RmEngine::push_edge(const ReedEdge& e) { impl_->push_edge(e); }
void RmEngine::finish() { impl_->finish(); }
RmStatus RmEngine::status() const { return impl_->status(); }
const RmOptions& RmEngine::options() const { return impl_->o; }
InstallationCalibration RmEngine::installation() const { return impl_->installation(); }

}  // namespace rimu
