#pragma once
// Is the platform turning? From the axial gyro against its locked mean, with hysteresis.

namespace rimu {

/// Turning after 3 samples with |ω_z − locked mean| above the threshold, still after 3
/// below it. Only the platform's motion: the vehicle's is VehicleDynamics'.
class TurnDetector {
 public:
  explicit TurnDetector(double threshold_rad_s) : threshold_(threshold_rad_s) {}
  enum class Change { none, started, stopped };
  Change update(double t, double wz, double locked_mean) {
    const double x = wz - locked_mean;
    if (x > threshold_ || x < -threshold_) {
      ++move_n_;
      still_n_ = 0;
    } else {
      ++still_n_;
      move_n_ = 0;
    }
    if (!turning_ && move_n_ >= 3) {
      turning_ = true;
      return Change::started;
    }
    if (turning_ && still_n_ >= 3) {
      turning_ = false;
      still_since_ = t;
      return Change::stopped;
    }
    return Change::none;
  }
  bool turning() const { return turning_; }
  /// Not turning, with 3 still samples in a row (a sample for the locked averages).
  bool settled() const { return !turning_ && still_n_ >= 3; }
  double still_since() const { return still_since_; }

 private:
  double threshold_;
  bool turning_ = false;
  int move_n_ = 0, still_n_ = 0;
  double still_since_ = 0.0;
};

}  // namespace rimu
