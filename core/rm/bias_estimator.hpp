#pragma once
// In-plane sensor errors from the last revolution: Eq. 12 (`mean`) or the harmonic
// least-squares fit of METHOD.md item 5 (`harmonic`).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/fixed_ring.hpp"
#include "core/rm/harmonic_sums.hpp"
#include "core/rm/rm_options.hpp"

namespace rimu {

/// One revolution window's fit of the in-plane (x/y) sensors. The correction applied to
/// the samples (Correction, BiasTracker) is built from it: for a coupling c the bias at zero
/// axial rate consistent with the window is b3 − c·(ref + γ).
struct BiasSolution {
  bool valid = false;
  /// The per-axis 4-parameter fit's own coefficients (METHOD.md item 5 literally).
  Eigen::Vector2d acc_c_axis = Eigen::Vector2d::Zero();
  Eigen::Vector2d gyr_c_axis = Eigen::Vector2d::Zero();
  /// Intercepts of the 3-parameter fit [1, cosθ, sinθ] of the signal (b3) and of q (γ):
  /// for any coupling c the consistent bias is b3 − c·γ (the 4-parameter b when c is its
  /// own c). With a once-per-revolution ripple q is nearly a cos/sin of θ, the 4-parameter
  /// c is ill-determined and its b noisy; b3 − c·γ with a well-determined c is not.
  Eigen::Vector2d acc_b3 = Eigen::Vector2d::Zero(), gyr_b3 = Eigen::Vector2d::Zero();
  double acc_z_b3 = 0.0;  ///< the same intercept of the axial force (its share c·f_z is in acc_b3)
  double gamma_a = 0.0, gamma_g = 0.0;
  double ref_g = 0.0, ref_a = 0.0;  ///< the window means of w and w²
  double period = 0.0;              ///< duration of the window's revolution [s]
  double angle = 0.0;               ///< signed known angle the window covers [rad]
  std::uint64_t first_seg = 0, last_seg = 0;  ///< ids of the window's segments
  HarmonicSums sums;                ///< the window's sums, centred (for CouplingEstimator)
};

/// Per-axis fit s = b + P·cosθ + Q·sinθ + c·q over a window, from centred sums
/// (4×4 LDLT; 3×3 without q when q has no spread). Returns [b, P, Q, c].
Eigen::Vector4d fit_axis(const Eigen::Matrix4d& gram, const Eigen::Vector4d& moments);

/// Keeps the per-segment sums of the last revolution and solves at each control point.
///
/// The window is the run of newest consecutive usable segments, in one direction, whose
/// known angles add up to at least 2π. `mean` needs exactly one revolution (a missed
/// closure on the window's boundary makes it 2π + one spacing: then no new solution);
/// `harmonic` takes the window as it is (its cos/sin terms absorb a partial turn).
class BiasEstimator {
 public:
  explicit BiasEstimator(BiasMethod method);

  /// A closed segment. usable = false (gap, clipping, overflow, direction change, first
  /// segment after acquisition) breaks the window. Returns its id.
  std::uint64_t add_segment(const HarmonicSums& sums, double known_angle, double duration, bool usable);
  void reset();
  /// The solution for the window ending at the newest segment, if there is one.
  std::optional<BiasSolution> solve() const;
  /// The newest segments cover a whole revolution.
  bool window_complete() const;

 private:
  struct Seg {
    HarmonicSums sums;
    double angle = 0.0, duration = 0.0;
    std::uint64_t id = 0;
  };
  // Number of newest segments forming the window (0: none).
  std::size_t window_length(double* angle) const;

  BiasMethod method_;
  FixedRing<Seg, 40> segs_;  // consecutive usable segments only; 40 ≥ 2M + margin
  std::uint64_t next_id_ = 1;
};

}  // namespace rimu
