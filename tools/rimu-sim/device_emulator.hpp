#pragma once
// The MTi-1's side of the Xbus configuration protocol for rimu-sim --pty/--tcp: states
// (waking, config, measurement), identity replies, output configuration and baud rate.
// Pure: fed with host frames and the wall-clock time, it returns the reply bytes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/messages.hpp"
#include "tools/rimu-sim/output_plan.hpp"

namespace rimu::sim {

/// What the emulated device says it is.
struct DeviceIdentity {
  std::uint32_t device_id = 0x0E300123;    ///< MTi-1 style (0x0E3xxxxx)
  std::string product_code = "MTi-1-8A7G6";
  xbus::FirmwareRevision firmware{1, 2, 0, 45u, 6789u};
};

/// The device's protocol state.
enum class DeviceState : std::uint8_t {
  waking,       ///< just powered on / reset: sent WakeUp, waits for WakeUpAck (no output)
  config,       ///< config state: no MTData2, answers configuration messages
  measurement,  ///< streams MTData2 per the output configuration
};
const char* to_string(DeviceState s);

/// Counters of what the device was asked.
struct EmulatorCounters {
  std::uint64_t requests = 0;  ///< host frames handled
  std::uint64_t errors = 0;    ///< Error replies sent
};

/**
 * @brief The emulated MTi-1's protocol behaviour (XBUS.md; details in docs/simulator.md).
 *
 * - power_on() / Reset: WakeUp is sent; a WakeUpAck within `wake_window_s` keeps the device
 *   in config state, otherwise it enters measurement when the window ends (on_time()).
 * - GoToConfig → ack, config state (MTData2 stops). GoToMeasurement → ack, measurement —
 *   unless the output needs more than the recorded baud rate carries (8N1: baud/10 bytes
 *   per second): then Error 41 and the device stays in config state.
 * - ReqDID / ReqProductCode / ReqFWRev / ReqOutputConfiguration / ReqBaudrate: answered in
 *   any state. SetOutputConfiguration (→ echo, or Error 53, OutputPlan rules) and SetBaudrate
 *   (→ ack, then the device talks at the new rate, or Error 32) only in config state; in measurement they get
 *   Error 4. Reset → ResetAck, then the power-on behaviour with the default configuration.
 * - Unknown messages get Error 4; frames with another BID and the host's own MTData2 or
 *   bridge MIDs are ignored.
 */
class DeviceEmulator {
 public:
  DeviceEmulator(OutputPlan defaults, double base_rate_hz, std::uint32_t baud, DeviceIdentity identity = {},
                 double wake_window_s = 0.5);

  /// Power-on at wall time `now` [s]: returns the WakeUp frame.
  std::vector<std::uint8_t> power_on(double now);

  /// One frame from the host at wall time `now`; returns the reply bytes (may be empty).
  std::vector<std::uint8_t> on_frame(const xbus::Frame& frame, double now);

  /// Time passed: ends the WakeUp window.
  void on_time(double now);

  DeviceState state() const { return state_; }
  bool measuring() const { return state_ == DeviceState::measurement; }
  const OutputPlan& plan() const { return plan_; }
  std::uint32_t baud() const { return baud_; }
  /// When the WakeUp window ends (only while waking).
  std::optional<double> wake_deadline() const;
  const EmulatorCounters& counters() const { return counters_; }
  /// The last state change or configuration, for the log ("" when none since the last call).
  std::string take_note();

 private:
  std::vector<std::uint8_t> error(std::uint8_t code, std::string why);
  std::vector<std::uint8_t> set_output_configuration(std::span<const std::uint8_t> payload);
  std::vector<std::uint8_t> set_baudrate(std::span<const std::uint8_t> payload);
  std::vector<std::uint8_t> go_to_measurement();
  void note(std::string text);

  OutputPlan defaults_;
  OutputPlan plan_;
  double base_rate_hz_;
  std::uint32_t baud_;
  DeviceIdentity identity_;
  double wake_window_s_;
  DeviceState state_ = DeviceState::waking;
  double wake_until_ = 0.0;
  EmulatorCounters counters_;
  std::string note_;
};

}  // namespace rimu::sim
