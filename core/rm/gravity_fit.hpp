#pragma once
// What the standstill fits against normal gravity share (issue 19 item 4): the state they
// report, and the gated mean of their residuals (AxialAccelerometer, InPlaneScale).
#include <optional>

#include "core/rm/fading_sum.hpp"
#include "core/rm/rm_options.hpp"

namespace rimu {

/// Normal gravity at the configured site (`site.latitude_deg`, `site.height_m`) [m/s²]; 0
/// without a latitude (the fits against it then say `no_site`).
double site_gravity(const RmOptions& o);

/// What an estimate against normal gravity waits for, or that it holds (`status`).
enum class GravityFitState {
  no_site,       ///< site.latitude_deg not given: normal gravity unknown
  unobservable,  ///< the axis's attitude hides this error from |f| = γ
  learning,      ///< standing, but fewer than 5 s of quiet standing so far
  estimated,     ///< an estimate holds (from standing, or loaded from calibration.json)
  held,          ///< estimated, kept for the next start and not applied in this run (`rm.axial_acc_tilted` next_start)
};
const char* to_string(GravityFitState s);

/**
 * @brief The time-weighted mean of a standstill fit's residuals over the newest `window`
 * seconds of quiet standing (FadingSum), handed out as a change once there are
 * `min_standing_s` of them, and refused beyond a limit: a change larger than what the
 * sensor's error can be is motion the detector missed, and the sums restart.
 */
class GatedResidual {
 public:
  static constexpr double min_standing_s = 5.0;

  void add(double residual, double duration, double window) { sum_.add(residual * duration, duration, window); }
  /// The change to apply now (then the sums are re-based as if the segments had been
  /// corrected with it), or nullopt: too little standing yet, or |change| > limit (refused).
  std::optional<double> take(double limit);
  void reset() { sum_.reset(); }
  double seconds() const { return sum_.d; }
  int rejected() const { return rejected_; }

 private:
  FadingSum sum_;
  int rejected_ = 0;
};

}  // namespace rimu
