#pragma once
// DeltaQ / DeltaV (the device's strapdown increments) as interval-mean rates.
#include <Eigen/Core>
#include <optional>

#include "core/device_time.hpp"

namespace rimu::xbus {

/// What the ingest reads as the inertial data (`device.inertial`, INTERFACES.md): the
/// Acceleration / RateOfTurn items, or the DeltaV / DeltaQ increments.
enum class InertialInput { rates, increments };

const char* to_string(InertialInput i);

/// The sensor frame a DeltaV's components are in (`sensor.deltav_frame`): its interval's
/// start or end. Xsens documents only "the sensor-fixed coordinate system"; `end` (the
/// frame the increment is reported in, at the sample's time) is the default.
enum class DeltaVFrame { start, end };

const char* to_string(DeltaVFrame f);

/// DeltaV / dt in the interval's mid frame: the DeltaV frame turned by half of DeltaQ's
/// rotation vector `angle` (DeltaQ = C_{S(t)}^{S(t−dt)}: v^mid = C(±angle/2)·v). For a
/// specific force constant in a frame that does not turn with the sensor it is exact: the
/// mean of that force, seen from the mid frame, without the sinc of a plain mean.
Eigen::Vector3d delta_v_in_mid_frame(const Eigen::Vector3d& delta_v, const Eigen::Vector3d& angle, DeltaVFrame frame);

/// |q| further than this from 1: DeltaQ is rejected (a float32 unit quaternion is within 1e-6).
inline constexpr double unit_quaternion_tolerance = 1e-3;

/**
 * @brief The rotation vector [rad] of the rotation DeltaQ = (w, x, y, z).
 *
 * Angle 2·atan2(|v|, w), axis v/|v| (q and −q are the same rotation: the shorter one is
 * taken, w ≥ 0); near zero angle the limit 2·v/w, so small rotations lose no precision.
 * nullopt when a component is not finite or |q| is further than `tolerance` from 1.
 */
std::optional<Eigen::Vector3d> rotation_vector(const Eigen::Vector4d& q, double tolerance = unit_quaternion_tolerance);

/**
 * @brief Turns each frame's DeltaQ / DeltaV into the means over its output interval:
 * gyr = rotation vector of DeltaQ / dt, acc = DeltaV / dt.
 *
 * dt is the SampleTimeFine step from the previous MTData2 when no sample was lost between
 * them (PacketCounter) and time went forward; otherwise the last such step, and before the
 * first the nominal interval (1 / device.output_rate_hz). The device integrates over its
 * own output interval, whatever the link lost.
 */
class IncrementRates {
 public:
  explicit IncrementRates(double nominal_interval_s) : dt_(nominal_interval_s) {}

  /// Notes the time of an MTData2 (every timed one, used or not); `contiguous`: no sample
  /// lost and no restart since the previous one. Returns the frame's interval [s].
  double note_time(DeviceNs t, bool contiguous) {
    if (have_t_ && contiguous && t > last_t_) dt_ = seconds_between(last_t_, t);
    have_t_ = true;
    last_t_ = t;
    return dt_;
  }

  /// The interval note_time() returned last.
  double interval() const { return dt_; }

 private:
  double dt_;
  DeviceNs last_t_ = 0;
  bool have_t_ = false;
};

}  // namespace rimu::xbus
