#pragma once
// A driving ground vehicle (docs/simulator.md "Driving"): kinematics of the route's segments,
// suspension, road and vibration, as the attitude of the vehicle frame V (x forward, y left,
// z up) w.r.t. local level L (ENU) and the acceleration of its origin, with rates and forces
// that are exact time derivatives of them.
//
// Longitudinal: speed v ≥ 0, acceleration a moving towards the segment's target at |ȧ| ≤ J
// (piecewise-constant jerk); a braking vehicle that would stop releases the brake with jerk
// a²/(2v), so a and v reach 0 together, and then stands (a = 0) until a target a > 0.
// Yaw: ψ̇ moves towards the target · min(1, v/v_turn) at |ψ̈| ≤ the profile's yaw acceleration.
// Suspension (second order, natural frequency ω₀, damping ζ):
//   p̈ = ω₀²(−k_p·a − p) − 2ζω₀ṗ          (pitch: nose down when braking)
//   q̈ = ω₀²(k_q·v·ψ̇ − q) − 2ζω₀q̇        (roll: outwards in a turn)
// Road and vibration scale with s = min(1, v/v_road) (zero when standing):
//   pitch/roll += s·Σ A_i sin(2π f_i t + φ_i),  f_i ∈ [0.3, 2] Hz
//   angular vibration: roll/pitch/yaw += s·Σ (R/ω_i) sin(ω_i t + φ_i), ω_i/2π ∈ [10, 30] Hz
//   linear vibration velocity (L): v_vib = s·Σ (A/ω_i) sin(ω_i t + φ_i)
// Terrain: the road's slope along the way σ(d) and across it κ(d) (left side up), functions of
// the distance d driven: Σ₃ Aᵢ sin(2π d/λᵢ + φᵢ) less its value at d = 0 (the start is where the
// ground's roll and pitch at rest say), λ ∈ [300, 3000] m along, [100, 1000] m across. So the
// standstills stand at different tilts, as on a real road.
// Attitude C_V^L = Rz(ψ₀+ψ+δψ)·Ry(θ₀+p−σ+…)·Rx(φ₀+q+κ+…) (a positive pitch is nose down); the
// origin moves along the heading ψ_h = ψ₀ + ψ up the slope:
//   v^L = v u + v_vib,  u = (cos σ cos ψ_h, cos σ sin ψ_h, sin σ),  a^L = dv^L/dt.
//
// The angles are w.r.t. the local level frame L at the vehicle's place (ENU, moving with it):
// ψ is the heading from east at the current place, v^L the velocity in that frame. The
// position (geodetic latitude φ, longitude λ, height h on WGS-84) follows from it:
//   dφ/dt = v_N/(R_M+h),  dλ/dt = v_E/((R_N+h) cos φ),  dh/dt = v_U,
// integrated node to node with Simpson's rule for the velocity (the radii at the midpoint),
// starting at (vehicle.latitude_deg, 0, 0).
//
// The state is integrated forward in steps of at most 1 ms (RK4 for the suspension, exact
// polynomials for the rest) and kept for a few seconds back; asking for an earlier time
// starts again from t = 0 (same result: everything is deterministic).
#include <Eigen/Core>
#include <array>
#include <deque>

#include "core/sim/drive_profile.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

/// The vehicle at one instant.
struct DriveState {
  Eigen::Matrix3d vehicle_to_level = Eigen::Matrix3d::Identity();  ///< C_V^L
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();          ///< ω_LV^V [rad/s]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< v^L [m/s]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< a^L = dv^L/dt [m/s²] (of the ENU components)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< (φ [rad], λ [rad], h [m]) of the origin
  double speed = 0.0;         ///< v [m/s] (along the heading, ≥ 0)
  double accel = 0.0;         ///< dv/dt [m/s²]
  double jerk = 0.0;          ///< d²v/dt² [m/s³]
  double yaw_rate = 0.0;      ///< ψ̇ of the route (no vibration) [rad/s]
  bool standing = false;      ///< no motion at all w.r.t. L
};

class GroundVehicle {
 public:
  /// `start_s`: when driving begins (before it the vehicle stands).
  GroundVehicle(const VehicleOptions& options, double start_s, std::uint64_t seed);

  DriveState at(double t);
  const DriveParams& params() const { return params_; }

  static constexpr double max_step = 1e-3;

 private:
  struct Node {
    double t = 0.0;
    double v = 0.0, a = 0.0, j = 0.0;        ///< j: jerk until the next node
    double psi = 0.0, r = 0.0, r_dot = 0.0;  ///< r_dot: yaw acceleration until the next node
    std::array<double, 4> susp{};            ///< p, ṗ, q, q̇
    double dist = 0.0;                       ///< distance driven [m]
    bool standing = true;
    Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< (φ, λ, h)
    Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< v^L at t
  };
  /// The smooth motion between node n0 and the next at time t (no suspension).
  struct Kinematics {
    double v = 0.0, a = 0.0, psi = 0.0, r = 0.0, s = 0.0, s_dot = 0.0;
    double grade = 0.0, grade_rate = 0.0, cross = 0.0, cross_rate = 0.0;  ///< σ, σ̇, κ, κ̇
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), acceleration = Eigen::Vector3d::Zero();
  };
  struct Wave {
    double amplitude = 0.0;
    double omega = 0.0;
    double phase = 0.0;
  };

  void reset();
  Kinematics kinematics(const Node& n0, double t, bool standing) const;
  /// The position at t ∈ [n0.t, next node]: Simpson over n0.vel, v(mid), v(t) = `v1`.
  Eigen::Vector3d position_at(const Node& n0, double t, bool standing, const Eigen::Vector3d& v1) const;
  Node step(Node& n);  // also sets n.j and n.r_dot, the polynomials until the new node
  void start_segment(double speed);
  std::array<double, 4> suspension_rhs(const std::array<double, 4>& x, double a, double v, double r) const;

  VehicleOptions options_;
  DriveParams params_;
  double start_s_;
  std::uint64_t seed_;
  Eigen::Matrix3d initial_;  ///< roll and pitch of the ground at rest
  double heading0_ = 0.0;
  Eigen::Vector3d start_pos_ = Eigen::Vector3d::Zero();  ///< (φ₀, 0, 0)
  std::array<std::vector<Wave>, 2> road_;        ///< pitch, roll
  std::array<std::vector<Wave>, 3> vib_angle_;   ///< roll, pitch, yaw (angle amplitudes)
  std::array<std::vector<Wave>, 3> vib_speed_;   ///< east, north, up (velocity amplitudes)
  std::array<std::vector<Wave>, 2> terrain_;     ///< slope along, across (ω: rad per metre)
  std::array<double, 2> terrain0_{};             ///< their values at d = 0

  RouteGenerator route_;
  DriveSegment segment_;
  double segment_end_ = 0.0;
  std::deque<Node> nodes_;
};

}  // namespace rimu::sim
