#pragma once
// What the RM core exposes about itself: state, estimates and counters (the `status`
// message), and the state changes it reports (the `event` message).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

namespace rimu {

enum class RmState { locked, spinup, rotating, stalled, lost };
const char* to_string(RmState state);

struct RmCounters {
  std::uint64_t samples = 0;
  std::uint64_t edges = 0;          ///< edges received
  std::uint64_t edges_ok = 0;       ///< closures accepted as control points
  std::uint64_t edges_debounced = 0;
  std::uint64_t closures_missed = 0;
  std::uint64_t closures_spurious = 0;
  std::uint64_t edges_lost = 0;     ///< reported lost by the source (seq gaps)
  std::uint64_t tracking_lost = 0;  ///< times tracking was lost
  std::uint64_t outputs = 0;
};

struct RmStatus {
  RmState state = RmState::locked;
  std::uint64_t rev = 0;
  double period_s = 0.0;        ///< last revolution period (0: unknown)
  double rate_rad_s = 0.0;      ///< platform rate, signed (0: unknown)
  Eigen::Vector2d acc_bias = Eigen::Vector2d::Zero();  ///< x/y, sensor frame [m/s^2]
  Eigen::Vector2d gyr_bias = Eigen::Vector2d::Zero();  ///< x/y, sensor frame [rad/s]
  bool bias_valid = false;
  bool axial_bias_valid = false;
  double axial_bias = 0.0;      ///< [rad/s]
  bool axial_scale_valid = false;
  double axial_scale = 0.0;     ///< relative scale error (0.001 = 0.1 %)
  static constexpr int max_magnets = 16;
  int magnets = 4;
  std::array<double, max_magnets> magnet_angles{};  ///< [rad], magnet 0 = 0
  RmCounters counters;
};

/// A state change, reported once when it happens.
struct RmEvent {
  double t = 0.0;
  std::string event;   ///< rotation_started | rotation_stalled | tracking_lost | tracking_regained | axial_calibrated | …
  std::string detail;  ///< a sentence for a person
};

}  // namespace rimu
