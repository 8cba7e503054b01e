#pragma once
// The platform axis's azimuth followed through the vehicle's turns.
#include <Eigen/Core>

namespace rimu {

/// Along a non-vertical axis the Earth's rate depends on where the axis points:
/// ω_ie·(sin φ·sin el + cos φ·cos el·cos az) (AxialCalibration). The start-up calibration knows
/// az₀ from `site.axis_azimuth_deg`; once the vehicle has turned by Δψ about the vertical
/// (counter-clockwise seen from above) the axis points to az₀ − Δψ, and a later standstill's
/// axial rate carries that Earth part, not the start's: up to 2·ω_ie·cos φ (19 °/h at 50°) after
/// a U-turn, which the axial-bias filter would otherwise take for bias.
///
/// Δψ is the published body rate's component along the vertical, less the Earth's own vertical
/// rate ω_ie·sin φ, summed over the outputs. The vertical is the specific force's direction at
/// the latest quiet standstill (B frame); the tilts the vehicle takes between stops enter only
/// as products of small angles. The transport rate (≈ 0.6 °/h at 15 m/s) is left out.
class AxisAzimuth {
 public:
  AxisAzimuth(double latitude_rad, double azimuth0_rad);
  /// An output: its angle increment in B [rad] over dt [s]. `body_frame` false (a pass-through
  /// output, the platform's turn in it) is skipped, and loses the azimuth when the vehicle is
  /// `moving` (a turn may be in it).
  void add(const Eigen::Vector3d& dth, double dt, bool body_frame, bool moving);
  /// A quiet standstill's mean specific force in B: the vertical and the axis's elevation
  /// from now on.
  void set_vertical(const Eigen::Vector3d& f);
  /// The azimuth is known: a vertical was seen and no turn was lost.
  bool valid() const { return have_up_ && !lost_; }
  /// The axis's azimuth now [rad, from north towards east, unwrapped].
  double azimuth() const { return az0_ - dpsi_; }
  /// The Earth's rate along +z now [rad/s], with the latest standstill's elevation.
  double earth_rate() const;

 private:
  double lat_, az0_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  double sin_el_ = 0.0;
  double dpsi_ = 0.0;
  /// Before the first vertical: the sum of the increments and their time (the vehicle stands
  /// or turns about the vertical then; projected once the vertical is known).
  Eigen::Vector3d pending_ = Eigen::Vector3d::Zero();
  double pending_s_ = 0.0;
  bool have_up_ = false, lost_ = false;
};

}  // namespace rimu
