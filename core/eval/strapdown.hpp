#pragma once
// A strapdown inertial mechanisation on the rotating WGS-84 Earth (core/earth_model.hpp),
// driven by increments: the navigation yardstick's integrator (METHOD.md "The yardstick",
// rimuctl eval --nav). Navigation frame L: local level ENU at the current place; state:
// position (φ, λ, h), velocity v^L, attitude C_B^L as a quaternion.
//
// One update per increment (dθ = ∫ω_IB^B dt, dv = ∫f^B dt over (t − dt, t]), the
// two-sample algorithm of KF-GINS / Shin (2005) written for ENU:
//   body rotation   φ_B = dθ + dθ₋ × dθ / 12                         (coning)
//   level rotation  ζ   = (ω_ie^L + ω_EL^L)·dt                         (Earth and transport rate)
//   attitude        C  ← exp(−[ζ×]) · C · exp([φ_B×])
//   velocity        dv_B = dv + ½ dθ × dv + (dθ₋ × dv + dv₋ × dθ) / 12  (rotation, sculling)
//                   v  ← v + (I − ½[ζ×]) C dv_B + (g^L − (2ω_ie^L + ω_EL^L) × v)·dt,
//                   g^L = (0, 0, −g(φ, h)),  g = γ(φ, h) + gravity_offset
//   position        trapezoid of v, radii at the interval's midpoint
// with the Earth terms at the interval's midpoint (one predictor pass at the start values,
// then the step again at the mean of start and predicted end). dθ₋, dv₋ are the previous
// increments scaled to this one's length (the sculling and coning terms assume equal
// intervals); none before the first. The increments are taken as they are: no coning or
// sculling inside them is assumed beyond what the two-sample terms model. Second order in
// dt: at 100 Hz on exact increments of a drive it stays within millimetres to centimetres
// over 60 s (tests/core/eval/strapdown_test.cpp).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/units.hpp"

namespace rimu::eval {

/// Position, velocity and attitude.
struct NavState {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< φ [rad], λ [rad], h [m]
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();  ///< v^L: east, north, up [m/s]
  Eigen::Quaterniond att = Eigen::Quaterniond::Identity();  ///< C_B^L
};

/// The Earth the mechanisation integrates on (rimu-sim's truth header "nav").
struct NavEarth {
  double omega = earth_rate;    ///< Earth rate [rad/s] (0: a non-rotating Earth)
  double gravity_offset = 0.0;  ///< g = normal gravity + this [m/s²]
  double gravity(double lat, double h) const;
};

/// exp of a rotation vector as a unit quaternion.
Eigen::Quaterniond rotation_vector_quaternion(const Eigen::Vector3d& phi);
/// The rotation vector of a unit quaternion (angle ≤ π).
Eigen::Vector3d quaternion_rotation_vector(const Eigen::Quaterniond& q);

class Strapdown {
 public:
  Strapdown(const NavState& start, const NavEarth& earth) : s_(start), earth_(earth) {}

  /// Integrates one increment over dt (> 0; an increment with dt ≤ 0 is ignored).
  void update(const Eigen::Vector3d& dth, const Eigen::Vector3d& dv, double dt);
  const NavState& state() const { return s_; }
  /// Replaces the state (an aided filter's correction); the previous increments stay for the
  /// next step's coning and sculling terms.
  void set_state(const NavState& s) { s_ = s; }
  const NavEarth& earth() const { return earth_; }

 private:
  NavState step(const NavState& s0, const Eigen::Vector3d& pos_mid, const Eigen::Vector3d& vel_mid,
                const Eigen::Vector3d& phi_b, const Eigen::Vector3d& dv_b, double dt) const;

  NavState s_;
  NavEarth earth_;
  bool has_prev_ = false;
  Eigen::Vector3d prev_dth_ = Eigen::Vector3d::Zero(), prev_dv_ = Eigen::Vector3d::Zero();
  double prev_dt_ = 0.0;
};

}  // namespace rimu::eval
