#include "core/sim/ground_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "core/earth_model.hpp"
#include "core/sim/rotations.hpp"
#include "core/units.hpp"

namespace rimu::sim {
namespace {

constexpr double keep_s = 5.0;  // how far back at() can go without starting again

struct WaveSum {
  double value = 0.0;
  double rate = 0.0;
};

// s·Σ A sin(ωt + φ) and its time derivative ṡ·Σ A sin + s·Σ Aω cos.
template <class Waves>
WaveSum wave_sum(const Waves& waves, double s, double s_dot, double t) {
  double sum = 0.0, dsum = 0.0;
  for (const auto& w : waves) {
    const double x = w.omega * t + w.phase;
    sum += w.amplitude * std::sin(x);
    dsum += w.amplitude * w.omega * std::cos(x);
  }
  return {s * sum, s_dot * sum + s * dsum};
}

}  // namespace

GroundVehicle::GroundVehicle(const VehicleOptions& options, double start_s, std::uint64_t seed)
    : options_(options),
      params_(drive_params(options)),
      start_s_(start_s),
      seed_(seed),
      initial_(body_to_level(options.attitude_deg[0] * deg_to_rad, options.attitude_deg[1] * deg_to_rad, 0.0)),
      heading0_(options.attitude_deg[2] * deg_to_rad),
      start_pos_(options.latitude_deg * deg_to_rad, 0.0, 0.0),
      route_(options, params_, seed) {
  // Road: three sinusoids per axis at 0.3–2 Hz; vibration: three per axis at 10–30 Hz. Their
  // amplitudes split the profile's amplitude with random weights.
  Rng road(seed, RngStream::vehicle_road);
  Rng vib(seed, RngStream::vehicle_vibration);
  auto waves = [](Rng& rng, double amplitude, double f_lo, double f_hi, bool rate_amplitude) {
    std::vector<Wave> w(3);
    double total = 0.0;
    for (Wave& x : w) {
      x.amplitude = 0.5 + 0.5 * rng.uniform();
      x.omega = two_pi * (f_lo + (f_hi - f_lo) * rng.uniform());
      x.phase = two_pi * rng.uniform();
      total += x.amplitude;
    }
    for (Wave& x : w) {
      x.amplitude *= amplitude / total;
      if (rate_amplitude) x.amplitude /= x.omega;  // a rate (or acceleration) amplitude: angle (velocity) A/ω
    }
    return w;
  };
  road_[0] = waves(road, params_.road_pitch, 0.3, 2.0, false);
  road_[1] = waves(road, params_.road_roll, 0.3, 2.0, false);
  for (int i = 0; i < 3; ++i) vib_angle_[i] = waves(vib, params_.vibration_rate, 10.0, 30.0, true);
  const double acc_scale[3] = {0.5, 0.5, 1.0};
  for (int i = 0; i < 3; ++i) vib_speed_[i] = waves(vib, params_.vibration_acc * acc_scale[i], 10.0, 30.0, true);
  // Terrain: "frequencies" in cycles per metre (wavelengths 300–3000 m along, 100–1000 m across).
  Rng terrain(seed, RngStream::vehicle_terrain);
  terrain_[0] = waves(terrain, params_.grade, 1.0 / 3000.0, 1.0 / 300.0, false);
  terrain_[1] = waves(terrain, params_.crossfall, 1.0 / 1000.0, 1.0 / 100.0, false);
  for (int i = 0; i < 2; ++i) terrain0_[i] = wave_sum(terrain_[i], 1.0, 0.0, 0.0).value;
  reset();
}

void GroundVehicle::reset() {
  route_ = RouteGenerator(options_, params_, seed_);
  segment_ = DriveSegment{start_s_, 0.0, 0.0, true};  // the standstill before driving
  segment_end_ = start_s_;
  nodes_.assign(1, Node{});
  nodes_.front().pos = start_pos_;
}

GroundVehicle::Kinematics GroundVehicle::kinematics(const Node& n0, double t, bool standing) const {
  Kinematics k;
  const double tau = t - n0.t;
  k.v = standing ? 0.0 : std::max(0.0, n0.v + n0.a * tau + 0.5 * n0.j * tau * tau);
  k.a = standing ? 0.0 : n0.a + n0.j * tau;
  k.psi = n0.psi + n0.r * tau + 0.5 * n0.r_dot * tau * tau;
  k.r = n0.r + n0.r_dot * tau;
  // The terrain at the distance driven; its rates are d/dt = v·d/dd.
  const double dist = standing ? n0.dist : n0.dist + n0.v * tau + 0.5 * n0.a * tau * tau + n0.j * tau * tau * tau / 6.0;
  const WaveSum grade = wave_sum(terrain_[0], 1.0, 0.0, dist), cross = wave_sum(terrain_[1], 1.0, 0.0, dist);
  k.grade = grade.value - terrain0_[0];
  k.grade_rate = k.v * grade.rate;
  k.cross = cross.value - terrain0_[1];
  k.cross_rate = k.v * cross.rate;
  // Road and vibration scale with the speed.
  const double vr = params_.road_speed;
  k.s = std::min(1.0, k.v / vr);
  k.s_dot = k.v < vr ? k.a / vr : 0.0;
  const double heading = heading0_ + k.psi;
  const Eigen::Vector3d fwd(std::cos(heading), std::sin(heading), 0.0), left(-std::sin(heading), std::cos(heading), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double cg = std::cos(k.grade), sg = std::sin(k.grade);
  // v^L = v·u, u = cos σ·fwd + sin σ·up; du/dt = ψ̇ cos σ·left + σ̇ (−sin σ·fwd + cos σ·up).
  // (Written term by term: on a level road every product is the level road's, bit for bit.)
  k.velocity = k.v * cg * fwd + k.v * sg * up;
  k.acceleration = k.a * cg * fwd + k.v * k.r * cg * left + k.a * sg * up +
                   k.v * k.grade_rate * (cg * up - sg * fwd);
  for (int i = 0; i < 3; ++i) {
    const WaveSum w = wave_sum(vib_speed_[i], k.s, k.s_dot, t);
    k.velocity[i] += w.value;
    k.acceleration[i] += w.rate;
  }
  return k;
}

Eigen::Vector3d GroundVehicle::position_at(const Node& n0, double t, bool standing, const Eigen::Vector3d& v1) const {
  const double h = t - n0.t;
  if (!(h > 0.0)) return n0.pos;
  const Eigen::Vector3d vm = kinematics(n0, n0.t + 0.5 * h, standing).velocity;
  const Eigen::Vector3d vbar = (n0.vel + 4.0 * vm + v1) / 6.0;  // Simpson: the mean velocity over [n0.t, t]
  const Eigen::Vector3d mid = n0.pos + 0.5 * h * earth::position_rate(n0.pos, vbar);
  return n0.pos + h * earth::position_rate(mid, vbar);
}

void GroundVehicle::start_segment(double speed) {
  segment_ = route_.next(speed);
  segment_end_ += segment_.duration_s;
}

std::array<double, 4> GroundVehicle::suspension_rhs(const std::array<double, 4>& x, double a, double v,
                                                    double r) const {
  const double w0 = two_pi * params_.suspension_hz;
  const double k2 = w0 * w0, c = 2.0 * params_.suspension_damping * w0;
  return {x[1], k2 * (-params_.pitch_gain * a - x[0]) - c * x[1], x[3],
          k2 * (params_.roll_gain * v * r - x[2]) - c * x[3]};
}

GroundVehicle::Node GroundVehicle::step(Node& n) {
  while (n.t >= segment_end_) start_segment(n.v);
  double dt = std::min(max_step, segment_end_ - n.t);
  const double jerk_limit = params_.jerk;
  const double target = segment_.stop ? (segment_.accel_mps2 < 0.0 ? segment_.accel_mps2 : -params_.max_brake)
                                      : segment_.accel_mps2;
  Node m;
  // --- longitudinal: piecewise-constant jerk ---
  double j = 0.0;
  bool land_stop = false, land_target = false;
  if (n.v == 0.0 && n.a == 0.0 && target <= 0.0) {
    j = 0.0;  // stands
  } else if (n.a < 0.0 && n.v > 0.0 && n.a * n.a / (2.0 * n.v) >= 0.95 * jerk_limit) {
    // About to stop: release the brake so that a and v reach zero together.
    j = n.a * n.a / (2.0 * n.v);
    const double t_stop = -n.a / j;
    if (t_stop <= dt) {
      dt = t_stop;
      land_stop = true;
    }
  } else if (target != n.a) {
    const double diff = target - n.a;
    j = diff > 0.0 ? jerk_limit : -jerk_limit;
    const double t_hit = std::abs(diff) / jerk_limit;
    if (t_hit <= dt) {
      dt = t_hit;
      land_target = true;
    }
  }
  double v1 = n.v + n.a * dt + 0.5 * j * dt * dt;
  if (!land_stop && v1 < 0.0) {
    // The speed would go negative: stop where it reaches zero (0.5 j τ² + a τ + v = 0).
    const double disc = std::max(0.0, n.a * n.a - 2.0 * j * n.v);
    dt = 2.0 * n.v / (-n.a + std::sqrt(disc));
    land_stop = true;
    land_target = false;
  }
  n.j = j;
  m.t = n.t + dt;
  if (land_stop) {
    m.v = 0.0;
    m.a = 0.0;
  } else {
    m.v = std::max(0.0, n.v + n.a * dt + 0.5 * j * dt * dt);
    m.a = land_target ? target : n.a + j * dt;
  }
  // --- yaw: the target scaled down at low speed, reached at a limited yaw acceleration ---
  const double r_target =
      segment_.stop ? 0.0 : segment_.yaw_rate_dps * deg_to_rad * std::min(1.0, n.v / params_.turn_speed);
  const double r_diff = r_target - n.r;
  if (std::abs(r_diff) <= params_.yaw_accel * dt) {
    n.r_dot = dt > 0.0 ? r_diff / dt : 0.0;
    m.r = r_target;
  } else {
    n.r_dot = std::copysign(params_.yaw_accel, r_diff);
    m.r = n.r + n.r_dot * dt;
  }
  m.psi = n.psi + 0.5 * (n.r + m.r) * dt;
  // --- suspension: RK4 with the step's exact inputs ---
  auto input = [&](double tau, double& a, double& v, double& r) {
    a = n.a + j * tau;
    v = n.v + n.a * tau + 0.5 * j * tau * tau;
    r = n.r + n.r_dot * tau;
  };
  auto rhs = [&](const std::array<double, 4>& x, double tau) {
    double a, v, r;
    input(tau, a, v, r);
    return suspension_rhs(x, a, v, r);
  };
  auto add = [](const std::array<double, 4>& x, const std::array<double, 4>& k, double h) {
    return std::array<double, 4>{x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2], x[3] + h * k[3]};
  };
  const auto k1 = rhs(n.susp, 0.0);
  const auto k2 = rhs(add(n.susp, k1, 0.5 * dt), 0.5 * dt);
  const auto k3 = rhs(add(n.susp, k2, 0.5 * dt), 0.5 * dt);
  const auto k4 = rhs(add(n.susp, k3, dt), dt);
  for (int i = 0; i < 4; ++i) m.susp[i] = n.susp[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  // Standing: the suspension has settled to far below anything measurable — make it exact.
  const bool still = m.v == 0.0 && m.a == 0.0 && m.r == 0.0;
  if (still && std::abs(m.susp[0]) < 1e-10 && std::abs(m.susp[1]) < 1e-9 && std::abs(m.susp[2]) < 1e-10 &&
      std::abs(m.susp[3]) < 1e-9) {
    m.susp = {};
  }
  m.standing = still && m.susp == std::array<double, 4>{};
  m.dist = n.dist + n.v * dt + 0.5 * n.a * dt * dt + j * dt * dt * dt / 6.0;
  const bool standing = n.standing && m.standing;
  m.vel = kinematics(n, m.t, standing).velocity;
  m.pos = position_at(n, m.t, standing, m.vel);
  return m;
}

DriveState GroundVehicle::at(double t) {
  if (t < nodes_.front().t) reset();
  while (nodes_.back().t <= t) {
    Node m = step(nodes_.back());
    nodes_.push_back(m);
  }
  while (nodes_.size() > 2 && nodes_[1].t < t - keep_s) nodes_.pop_front();
  // The interval [n0, n1) that holds t.
  const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), t, [](double x, const Node& n) { return x < n.t; });
  const Node& n0 = *(it - 1);
  const Node& n1 = *it;
  const double tau = t - n0.t, h = n1.t - n0.t;

  DriveState d;
  const bool standing = n0.standing && n1.standing;
  const Kinematics k = kinematics(n0, t, standing);
  const double v = k.v, a = k.a, psi = k.psi, r = k.r;
  // Suspension: cubic Hermite through the RK4 nodes; its derivative is the rate.
  const double u = h > 0.0 ? tau / h : 0.0;
  auto hermite = [&](int i, double& value, double& rate) {
    const double p0 = n0.susp[i], m0 = n0.susp[i + 1], p1 = n1.susp[i], m1 = n1.susp[i + 1];
    const double u2 = u * u, u3 = u2 * u;
    value = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * h * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * h * m1;
    rate = h > 0.0 ? ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * h * m0 + (-6 * u2 + 6 * u) * p1 +
                      (3 * u2 - 2 * u) * h * m1) /
                         h
                   : m0;
  };
  double p, p_dot, q, q_dot;
  hermite(0, p, p_dot);
  hermite(2, q, q_dot);
  const double s = k.s, s_dot = k.s_dot;
  const WaveSum road_pitch = wave_sum(road_[0], s, s_dot, t);
  const WaveSum road_roll = wave_sum(road_[1], s, s_dot, t);
  const WaveSum vib_roll = wave_sum(vib_angle_[0], s, s_dot, t);
  const WaveSum vib_pitch = wave_sum(vib_angle_[1], s, s_dot, t);
  const WaveSum vib_yaw = wave_sum(vib_angle_[2], s, s_dot, t);

  const double roll = q + k.cross + road_roll.value + vib_roll.value;
  const double pitch = p - k.grade + road_pitch.value + vib_pitch.value;
  const double yaw = heading0_ + psi + vib_yaw.value;
  const double roll_dot = q_dot + k.cross_rate + road_roll.rate + vib_roll.rate;
  const double pitch_dot = p_dot - k.grade_rate + road_pitch.rate + vib_pitch.rate;
  const double yaw_dot = r + vib_yaw.rate;
  // C_V^L = Rz(ψ)·Ry(θ)·Rx(φ) on top of the ground's roll and pitch at rest; ω_LV^V from the
  // Euler rates (z-y-x): (φ̇ − ψ̇ sin θ, θ̇ cos φ + ψ̇ sin φ cos θ, −θ̇ sin φ + ψ̇ cos φ cos θ).
  const Eigen::Matrix3d c_motion = body_to_level(roll, pitch, yaw);
  const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch), cp = std::cos(pitch);
  const Eigen::Vector3d w_motion(roll_dot - yaw_dot * sp, pitch_dot * cr + yaw_dot * sr * cp,
                                 -pitch_dot * sr + yaw_dot * cr * cp);
  // The ground's tilt at rest is a constant rotation below the motion: C_V^L = C_motion·C_ground.
  d.vehicle_to_level = c_motion * initial_;
  d.rate = initial_.transpose() * w_motion;

  d.velocity = k.velocity;
  d.acceleration = k.acceleration;
  d.position = position_at(n0, t, standing, k.velocity);
  d.speed = v;
  d.accel = a;
  d.jerk = standing ? 0.0 : n0.j;
  d.yaw_rate = r;
  d.standing = standing;
  return d;
}

}  // namespace rimu::sim
