#pragma once
// Whole standing revolutions that agree, handed on in blocks: what counts as standing for
// the fits against normal gravity (AxialAccelerometer, InPlaneScale).
#include <optional>

#include <Eigen/Core>

namespace rimu {

/**
 * @brief Quiet standing segments gathered into whole revolutions, and the revolutions of one
 * standstill that agree handed on in blocks of at least `hold_s`.
 *
 * Any motion the vehicle detector takes for standing (a car cruising on a smooth road, a
 * smooth start from rest) moves the specific force: the road's heave by mg from one
 * revolution to the next, an acceleration a lengthens |f| by a²/2γ and tilts the car on its
 * springs. A fit against |f| = γ would read it as sensor error (380 ppm of in-plane scale
 * after 300 s of `gentle` driving on a lateral axis, 0.5 mg of axial accelerometer error on
 * a vertical one, both measured). Standing, white noise alone moves a revolution's mean, by
 * N·√(1/T₁ + 1/T₂) between two; so:
 * - a revolution counts only when it agrees with the one before within 6 of those in every
 *   component, and only agreeing runs go on (their first two together), as AxialStillness
 *   does for the axial gyro. A whole revolution also cancels what turns with the platform;
 * - a steady acceleration keeps successive revolutions alike, but not like the standstill's
 *   first agreeing revolution, the reference: within one standstill the specific force
 *   cannot move, so a revolution that disagrees with it ends what this standstill gives
 *   (until the vehicle has moved and stands again);
 * - a standstill's agreeing revolutions are held back until they span `hold_s`: a false
 *   standstill in motion (4.8 s at ≈ 0.6 m/s² in a `gentle` drive, measured) is over before
 *   it counts.
 * The owner may close the standstill too (`close`): a block whose fit says the sensor moved
 * more than it can is motion with a reference of its own.
 *
 * The caller passes the segments' means as read (not corrected by an estimate that may
 * change within the standstill), interrupts on a segment it cannot use, and ends the
 * standstill when the vehicle moves.
 */
class StandingRevolutions {
 public:
  /// A span of whole revolutions: ∫f dt and its duration.
  struct Block {
    Eigen::Vector3d integral = Eigen::Vector3d::Zero();
    double duration = 0.0;
    int segments = 0;
    Eigen::Vector3d mean() const { return integral / duration; }
    void add(const Block& b);
  };

  static constexpr double hold_s = 10.0;

  /// `segments` per revolution (the magnets); the accelerometers' white noise N [m/s²/√Hz].
  StandingRevolutions(int segments, double noise_density) : segments_(segments), noise_density_(noise_density) {}

  /// A quiet standing segment's mean specific force (as read) and duration [s]: a block once
  /// the standstill's agreeing revolutions since the last block span `hold_s`.
  std::optional<Block> add(const Eigen::Vector3d& mean, double duration);
  /// A segment that cannot be used: the revolution so far goes.
  void interrupt();
  /// The vehicle moves: the standstill's reference goes too (the next standstill has its own).
  void end_standstill();
  /// Nothing more from this standstill.
  void close() { closed_ = true; }
  /// Revolutions refused: disagreeing with the one before, or with the reference.
  int disagreed() const { return disagreed_; }

 private:
  bool agree(const Block& a, const Block& b) const;

  int segments_;
  double noise_density_;
  Block now_;
  std::optional<Block> previous_;
  bool previous_used_ = false;     ///< previous_ is in a block already
  std::optional<Block> reference_; ///< this standstill's first agreeing revolution
  bool closed_ = false;            ///< nothing more from this standstill
  Block pending_;                  ///< agreeing revolutions held back (hold_s)
  int disagreed_ = 0;
};

}  // namespace rimu
