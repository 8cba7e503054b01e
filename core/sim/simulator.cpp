#include "core/sim/simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/imu_sample.hpp"
#include "core/sim/rotations.hpp"

namespace rimu::sim {
namespace {

constexpr double ticks_per_second = 10000.0;  // SampleTimeFine
constexpr std::size_t max_history = 1'000'000;

}  // namespace

namespace {

const SimOptions& checked(const SimOptions& options) {
  if (const auto ok = validate(options); !ok) throw std::invalid_argument(ok.error().text());
  return options;
}

double triad_rate(const SimOptions& o) {
  return o.sensor.sampling == Sampling::mean ? o.sensor.internal_rate_hz : o.sensor.rate_hz;
}

/// The rotation by the rotation vector `phi`.
Eigen::Quaterniond rotation_of(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

/// DeltaQ of a point sample: the rotation gyr·dt, (w, x, y, z) (what the encoders wrote
/// before issue 19, bit for bit).
Eigen::Vector4d point_delta_q(const Eigen::Vector3d& w, double dt) {
  const double angle = w.norm() * dt;
  if (angle == 0.0) return {1.0, 0.0, 0.0, 0.0};
  const Eigen::Vector3d v = std::sin(0.5 * angle) * w.normalized();
  return {std::cos(0.5 * angle), v.x(), v.y(), v.z()};
}

/// ∫₀¹ exp(s[α×]) ds · ν: ν + α×ν/2 + α×(α×ν)/6 + … exactly for a constant rate over the
/// internal interval (the two-sample algorithm's rotation term, without its O(|α|²) error).
Eigen::Vector3d rotation_compensated(const Eigen::Vector3d& alpha, const Eigen::Vector3d& nu) {
  const double a2 = alpha.squaredNorm();
  double c1 = 0.5, c2 = 1.0 / 6.0;  // (1 − cos a)/a², (a − sin a)/a³
  if (a2 > 1e-8) {
    const double a = std::sqrt(a2);
    c1 = (1.0 - std::cos(a)) / a2;
    c2 = (a - std::sin(a)) / (a2 * a);
  } else {
    c1 -= a2 / 24.0;
    c2 -= a2 / 120.0;
  }
  const Eigen::Vector3d axn = alpha.cross(nu);
  return nu + c1 * axn + c2 * alpha.cross(axn);
}

// 3-point Gauss–Legendre on [0, 1].
constexpr double gl_node[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double gl_weight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

}  // namespace

Simulator::Simulator(const SimOptions& options)
    : options_(checked(options)),
      count_(rimu::sim::sample_count(options)),
      start_time_(static_cast<double>(options.output.sample_time_fine_start) / ticks_per_second),
      dt_(1.0 / options.sensor.rate_hz),
      magnet_angles_(magnet_angles_rad(options.reed)),
      vehicle_(options.vehicle, options.platform.locked_s + options.platform.ramp_s + options.vehicle.standstill_s,
               options.seed),
      motion_(options.platform),
      geometry_(options.platform),
      ring_(magnet_angles_, options.reed.half_width_deg * deg_to_rad),
      reed_(options.reed, options.seed),
      gyro_(gyro_params(options.sensor.gyro), triad_rate(options), Rng(options.seed, RngStream::gyro)),
      acc_(acc_params(options.sensor.acc), triad_rate(options), Rng(options.seed, RngStream::acc)),
      mean_(options.sensor.sampling == Sampling::mean),
      internal_per_output_(mean_ ? static_cast<int>(std::llround(options.sensor.internal_rate_hz / options.sensor.rate_hz)) : 1),
      keep_states_(mean_ || options.sensor.hr_delay_s > 0.0) {
  if (keep_states_) states_.push_back(motion_.state());
  const PlatformState& p = motion_.state();
  const int k = ring_.window_at(p.theta);
  reed_.start(p.t, k);
  if (k >= 0) {
    SimClosure c;
    c.magnet = k;
    c.t_close = p.t;
    c.partial = true;  // closed before the stream began: its start is not an edge
    c.still = p.rate == 0.0;
    window_ = c;
  }
}

std::uint64_t Simulator::tick_offset(std::uint64_t i) const {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(i) * ticks_per_second / options_.sensor.rate_hz));
}

double Simulator::sample_time(std::uint64_t i) const {
  return static_cast<double>(tick_offset(i)) / ticks_per_second;
}

bool Simulator::next(SimStep& step) {
  if (index_ >= count_) return false;
  step.edges.clear();
  step.closures.clear();
  step.sample = SimSample{};
  compute_sample(step.sample);

  const double t_next = sample_time(index_ + 1);
  if (keep_states_) states_.assign({motion_.state()});
  motion_.advance_to(t_next, [&](const PlatformState& a, const PlatformState& b) {
    if (keep_states_) states_.push_back(b);
    on_substep(a, b, step);
  });
  reed_.run_until(t_next);
  const bool last = index_ + 1 == count_;
  if (last) {
    reed_.finish(t_next);
    if (window_) {
      window_->partial = true;
      step.closures.push_back(*window_);
      window_.reset();
    }
  }
  reed_.take_edges(t_next, step.edges);
  reed_.take_spurious(step.closures);
  ++index_;
  return true;
}

void Simulator::compute_sample(SimSample& s) {
  const std::uint64_t offset = tick_offset(index_);
  s.index = index_;
  s.ticks = options_.output.sample_time_fine_start + offset;
  s.t = static_cast<double>(s.ticks) / ticks_per_second;
  s.t_sim = static_cast<double>(offset) / ticks_per_second;
  s.sample_time_fine = static_cast<std::uint32_t>(s.ticks);  // wraps at 2^32
  s.packet_counter = static_cast<std::uint16_t>(options_.output.packet_counter_start + index_);

  const PlatformState p = motion_.make_state(motion_.state().t, motion_.state().theta);
  if (mean_) {
    compute_mean_sample(s, p);
    return;
  }
  const VehicleState v = vehicle_.at(s.t_sim);
  const Eigen::Matrix3d c_sb = geometry_.sensor_to_body(p.theta);
  const Eigen::Matrix3d c_bs = c_sb.transpose();

  const Eigen::Vector3d w_s = c_bs * v.rate + geometry_.platform_rate(p);
  const Eigen::Vector3d f_s =
      c_bs * (v.specific_force + geometry_.lever_arm_acceleration(p, c_sb, v.rate, v.rate_dot));

  const SensorTriad::Reading g = gyro_.measure(w_s, s.t_sim, f_s);
  const SensorTriad::Reading a = acc_.measure(f_s, s.t_sim);
  s.gyr = g.value;
  s.acc = a.value;
  for (std::size_t i = 0; i < 3; ++i) {
    if (a.clipped[i]) s.status |= status_bits::acc_clip_x << i;
    if (g.clipped[i]) s.status |= status_bits::gyr_clip_x << i;
  }
  if (s.status != 0) s.status |= status_bits::clipping;

  noise_w_ += c_sb * g.white * dt_;
  noise_f_ += c_sb * a.white * dt_;
  drift_w_ += c_sb * g.drift * dt_;
  s.gyr_hr = s.gyr;
  s.acc_hr = s.acc;
  if (options_.sensor.hr_delay_s > 0.0) {
    const double td = std::max(0.0, s.t_sim - options_.sensor.hr_delay_s);
    const SensorInput d = sensor_input(platform_at(td), vehicle_.at(td));
    s.gyr_hr = gyro_.reading_with(d.w, g, d.f);
    s.acc_hr = acc_.reading_with(d.f, a);
  }
  s.delta_q = point_delta_q(s.gyr, dt_);
  s.delta_v = s.acc * dt_;
  fill_truth(s, v, p);
  s.true_fm = s.true_f;
  s.true_wm = s.true_w;
}

void Simulator::fill_truth(SimSample& s, const VehicleState& v, const PlatformState& p) const {
  s.true_f = v.specific_force;
  s.true_w = v.rate;
  s.standing = v.standing;
  s.speed = v.speed;
  s.angle = p.theta;
  s.platform_rate = p.rate;
  s.noise_w = noise_w_;
  s.noise_f = noise_f_;
  s.drift_w = drift_w_;
  s.position = v.position;
  s.velocity = v.velocity;
  s.attitude = v.body_to_level;
}

PlatformState Simulator::platform_at(double t) const {
  if (states_.empty() || t <= states_.front().t) {
    const PlatformState& a = states_.empty() ? motion_.state() : states_.front();
    return motion_.make_state(a.t, a.theta);
  }
  for (std::size_t i = 1; i < states_.size(); ++i) {
    if (t <= states_[i].t) return motion_.make_state(t, hermite_angle(states_[i - 1], states_[i], t));
  }
  const PlatformState& b = states_.back();
  return motion_.make_state(b.t, b.theta);
}

Simulator::SensorInput Simulator::sensor_input(const PlatformState& p, const VehicleState& v) const {
  const Eigen::Matrix3d c_sb = geometry_.sensor_to_body(p.theta);
  const Eigen::Matrix3d c_bs = c_sb.transpose();
  SensorInput in;
  in.w = c_bs * v.rate + geometry_.platform_rate(p);
  in.f = c_bs * (v.specific_force + geometry_.lever_arm_acceleration(p, c_sb, v.rate, v.rate_dot));
  return in;
}

void Simulator::compute_mean_sample(SimSample& s, const PlatformState& p) {
  // The output interval (t_prev, t]. The first sample is the one internal interval before 0
  // (the integration starts there, whatever the output rate: the same internal samples and
  // noise draws at every output rate).
  const double t1 = s.t_sim;
  const int m = index_ == 0 ? 1 : internal_per_output_;
  const double t0 = index_ == 0 ? t1 - 1.0 / options_.sensor.internal_rate_hz : sample_time(index_ - 1);
  const double h = (t1 - t0) / m;
  const double hr_t = std::max(0.0, t1 - options_.sensor.hr_delay_s);

  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_f = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_tw = Eigen::Vector3d::Zero(), sum_tf = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // C_{S_k}^{S_start}
  Eigen::Vector3d dv_start = Eigen::Vector3d::Zero();
  SensorTriad::Reading last_g, last_a;
  for (int k = 0; k < m; ++k) {
    const double a = t0 + h * k;
    SensorInput mean_in;
    for (int j = 0; j < 3; ++j) {
      const double tau = std::max(0.0, a + h * gl_node[j]);
      const VehicleState vj = vehicle_.at(tau);
      const SensorInput in = sensor_input(platform_at(tau), vj);
      mean_in.w += gl_weight[j] * in.w;
      mean_in.f += gl_weight[j] * in.f;
      sum_tw += gl_weight[j] * vj.rate;
      sum_tf += gl_weight[j] * vj.specific_force;
    }
    // The errors act on the internal interval's mean input (≈ the instantaneous value at the
    // internal rate); the warm-up at the interval's middle.
    const double t_mid = a + 0.5 * h;
    const SensorTriad::Reading g = gyro_.measure(mean_in.w, t_mid, mean_in.f);
    const SensorTriad::Reading r = acc_.measure(mean_in.f, t_mid);
    sum_w += g.value;
    sum_f += r.value;
    for (std::size_t i = 0; i < 3; ++i) {
      if (r.clipped[i]) s.status |= status_bits::acc_clip_x << i;
      if (g.clipped[i]) s.status |= status_bits::gyr_clip_x << i;
    }
    const Eigen::Matrix3d c_mid = geometry_.sensor_to_body(platform_at(std::max(0.0, a + 0.5 * h)).theta);
    noise_w_ += c_mid * g.white * h;
    noise_f_ += c_mid * r.white * h;
    drift_w_ += c_mid * g.drift * h;

    // Strapdown increments of the internal interval (Savage's two-sample coning/sculling):
    //   φ = α + α_prev×α/12,  Δv = ν + α×ν/2 + … + (α_prev×ν + ν_prev×α)/12  (frame at its start)
    const Eigen::Vector3d alpha = g.value * h, nu = r.value * h;
    const Eigen::Vector3d phi = alpha + prev_alpha_.cross(alpha) / 12.0;
    const Eigen::Vector3d dv = rotation_compensated(alpha, nu) + (prev_alpha_.cross(nu) + prev_nu_.cross(alpha)) / 12.0;
    dv_start += q * dv;
    q = (q * rotation_of(phi)).normalized();
    prev_alpha_ = alpha;
    prev_nu_ = nu;
    last_g = g;
    last_a = r;
  }
  if (s.status != 0) s.status |= status_bits::clipping;
  s.gyr = sum_w / m;
  s.acc = sum_f / m;
  s.true_wm = sum_tw / m;
  s.true_fm = sum_tf / m;
  s.delta_q = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  s.delta_v = options_.sensor.deltav_frame == DeltaVFrame::start ? dv_start : Eigen::Vector3d(q.conjugate() * dv_start);
  // HR: the point value at t − delay with the last internal sample's bias and noise.
  const SensorInput hr = sensor_input(platform_at(hr_t), vehicle_.at(hr_t));
  s.gyr_hr = gyro_.reading_with(hr.w, last_g, hr.f);
  s.acc_hr = acc_.reading_with(hr.f, last_a);

  fill_truth(s, vehicle_.at(t1), p);
}

void Simulator::on_substep(const PlatformState& a, const PlatformState& b, SimStep& step) {
  const bool reversed = a.rate * b.rate < 0.0;
  if (window_) {
    if (a.rate == 0.0 || b.rate == 0.0 || reversed) {
      window_->still = true;
      history_.clear();
    } else if (!window_->still && !window_->partial && history_.size() < max_history) {
      history_.push_back(b);
    }
  }
  transitions_.clear();
  ring_.transitions(a, b, transitions_);
  for (const MagnetRing::Transition& tr : transitions_) {
    if (tr.from >= 0) {
      reed_.leave(tr.t);
      close_window(tr.t, step);
    }
    if (tr.to >= 0) {
      SimClosure c;
      c.magnet = tr.to;
      c.t_close = tr.t;
      c.still = b.rate == 0.0 || reversed;
      c.missed = !reed_.enter(tr.t, tr.to);
      window_ = c;
      history_.assign({a, b});
    }
  }
}

void Simulator::close_window(double t, SimStep& step) {
  if (!window_) return;
  window_->t_open = t;
  if (!window_->still && !window_->partial) window_->angle = angle_at(window_->centre());
  step.closures.push_back(*window_);
  window_.reset();
  history_.clear();
}

std::optional<double> Simulator::angle_at(double t) const {
  for (std::size_t i = 1; i < history_.size(); ++i) {
    if (history_[i - 1].t <= t && t <= history_[i].t) return hermite_angle(history_[i - 1], history_[i], t);
  }
  return std::nullopt;
}

}  // namespace rimu::sim
