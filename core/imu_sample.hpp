#pragma once
// One raw IMU sample as the device measured it (sensor frame S).
#include <Eigen/Core>
#include <cstdint>

#include "core/device_time.hpp"

namespace rimu {

/// StatusWord bits the core looks at (XBUS.md).
namespace status_bits {
inline constexpr std::uint32_t acc_clip_x = 1u << 8;
inline constexpr std::uint32_t acc_clip_y = 1u << 9;
inline constexpr std::uint32_t acc_clip_z = 1u << 10;
inline constexpr std::uint32_t gyr_clip_x = 1u << 11;
inline constexpr std::uint32_t gyr_clip_y = 1u << 12;
inline constexpr std::uint32_t gyr_clip_z = 1u << 13;
inline constexpr std::uint32_t clipping = 1u << 19;
inline constexpr std::uint32_t any_clip = acc_clip_x | acc_clip_y | acc_clip_z | gyr_clip_x |
                                          gyr_clip_y | gyr_clip_z | clipping;
}  // namespace status_bits

/// What a sample's acc and gyr are over time (docs/method-implementation.md "What a sample
/// is"); the core takes each kind's angle where its values hold.
enum class SampleKind : std::uint8_t {
  rates,       ///< Acceleration / RateOfTurn: as `sensor.sampling` says (interval mean or point)
  high_rate,   ///< AccelerationHR / RateOfTurnHR: point values at t − `sensor.hr_delay_s`
  increments,  ///< DeltaQ / DeltaV over the interval ending at t, ÷ its length, in the interval's mid frame
};

/// A raw sample in the sensor frame S, timestamped in device time.
struct ImuSample {
  DeviceNs t_ns = 0;  ///< device time [ns]: SampleTimeFine unwrapped past 2^32, × 100 000
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();  ///< specific force [m/s^2], frame S
  Eigen::Vector3d gyr = Eigen::Vector3d::Zero();  ///< angular rate [rad/s], frame S
  std::uint32_t status = 0;                       ///< StatusWord (0 when not sent)
  std::uint16_t counter = 0;                      ///< PacketCounter (wraps at 2^16)
  SampleKind kind = SampleKind::rates;            ///< which items acc and gyr came from
};

}  // namespace rimu
