#pragma once
// Closures → control points with a magnet index, by incremental tracking (METHOD.md item 3).
#include <cstddef>
#include <cstdint>

#include "core/fixed_ring.hpp"
#include "core/rm/magnet_calibration.hpp"
#include "core/rm/rm_options.hpp"

namespace rimu {

/// What the engine measured about one debounced closure of a turning platform.
struct ClosureObservation {
  double t = 0.0;      ///< centre time (control-point time candidate)
  double angle = 0.0;  ///< cumulative axial gyro angle at the centre [rad]
  double width = 0.0;  ///< |gyro angle between its closing and opening edges| [rad]
};

/// The tracker's verdict on one closure.
struct TrackDecision {
  enum class Kind {
    accepted,   ///< a control point at `magnet`
    acquired,   ///< the first control point: index acquired at `magnet`
    reacquired, ///< `wide`: a wide closure contradicted tracking; re-anchored at magnet 0
    spurious,   ///< not at a magnet (a step near 0, off every magnet, or too narrow)
    waiting,    ///< index not acquired yet (`wide` before the first wide closure)
    lost        ///< steps inconsistent: tracking lost
  };
  Kind kind = Kind::waiting;
  int magnet = -1;
  std::int64_t steps = 0;    ///< signed magnet steps since the previous control point
  double known = 0.0;        ///< signed known angle since the previous control point [rad]
  double residual = 0.0;     ///< gyro step − known [rad]
  bool wide = false;
  bool first = false;        ///< no previous control point to form a segment with
};

/// Assigns closures to magnets from the gyro angle since the previous control point:
/// the nearest multiple of the (calibrated) magnet separations. Never from the angle since
/// start (0.1 % axial scale error slips a 90° index in minutes). A step of n > 1 magnets
/// means n − 1 missed closures; a step near 0, or off every magnet by more than
/// `index_tolerance` of the spacing, or a closure narrower than `min_width_ratio` × the
/// median width, is spurious and ignored (the next step is measured from the last accepted
/// control point). Three rejected closures in a row mean tracking is lost.
///
/// Index acquisition: `start` — the platform rests on magnet 0 (θ = 0) until it turns
/// (`start_from_rest`); the first closure is then assigned from the angle turned since
/// rest (normally magnet 1, or M−1 turning backwards; n = 0 allowed if it rested just
/// before magnet 0). `wide` — the index magnet's closure is wider: angular width ≥
/// `wide_ratio` × the median of the recent normal closures. It (re-)acquires the index
/// and, once tracking, must fall on magnet 0 or tracking is re-anchored.
class ControlPointTracker {
 public:
  ControlPointTracker(const RmOptions& o, const MagnetCalibration& magnets);

  /// `start`: the platform rests at magnet 0; `angle` is the cumulative gyro angle there.
  void start_from_rest(double angle);
  /// Tracking lost (gap, stall logic, ...): wait for re-acquisition.
  void lose();
  /// Applies a known relative axial scale error to measured steps (AxialCalibration).
  void set_axial_scale(double s) { scale_ = 1.0 + s; }

  TrackDecision on_closure(const ClosureObservation& c);

  bool acquired() const { return acquired_; }
  bool has_control_point() const { return has_cp_; }
  std::int64_t position() const { return pos_; }  ///< absolute magnet position of the last control point
  int magnet() const;
  double last_angle() const { return last_a_; }
  double last_t() const { return last_t_; }
  int direction() const { return dir_; }
  double median_width() const;

 private:
  bool is_wide(double w) const;
  void add_width(double w);
  /// Not yet acquired: a wide closure is magnet 0.
  TrackDecision acquire(const ClosureObservation& c, bool wide);
  /// The count of magnets n whose separation from the last control point is nearest to
  /// `step` [rad], and its residual.
  std::int64_t nearest_step(double step, double& residual) const;
  /// A closure that fits n magnets on: the new control point.
  TrackDecision accept(const ClosureObservation& c, std::int64_t n, bool wide, TrackDecision d);

  const RmOptions& o_;
  const MagnetCalibration& mag_;
  int m_;
  double spacing_;
  double scale_ = 1.0;
  bool acquired_ = false;
  bool has_cp_ = false;      // last_a_/last_t_ refer to a control point (not the rest position)
  bool from_rest_ = false;   // next closure is measured from the rest position
  std::int64_t pos_ = 0;
  double last_a_ = 0.0;
  double last_t_ = 0.0;
  int dir_ = 0;
  int rejects_ = 0;
  static constexpr std::size_t kWidths = 16;
  FixedRing<double, kWidths> widths_;  ///< the newest closure widths
};

}  // namespace rimu
