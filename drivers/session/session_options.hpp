#pragma once
// What the device session does on connect: the output configuration it asks for, the baud
// rate change, and the per-step timeout and tries (from rimud's config section `device`).
#include "core/expected.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/xbus/increments.hpp"
#include "drivers/xbus/messages.hpp"

namespace rimu::session {

/**
 * @brief Options of one device session (one handshake on one open link).
 *
 * rimud's config holds them as they are (config::DeviceOptions::session: configure,
 * set_baud, step_timeout_s, step_retries); the daemon fills in the rest:
 * @code
 * SessionOptions s = device.session;
 * s.output = output_settings(device.output_rate_hz, device.high_rate, device.high_rate_hz, device.inertial);
 * s.line_baud = <the rate the serial line is open at>;   // 0 for tcp / rfcomm
 * @endcode
 */
struct SessionOptions {
  /// false: passive listening, the session sends nothing and ends at once.
  bool configure = true;
  /// SetOutputConfiguration payload; empty: the output configuration is left alone.
  std::vector<xbus::OutputSetting> output;
  /// The rate the line is open at now; 0 when the link is not a serial line the host can
  /// re-open at another rate (tcp, rfcomm). Used in hints and to decide on SetBaudrate.
  std::uint32_t line_baud = 115200;
  /// Baud rate to switch the device to after configuring; 0 keeps the current one. Only
  /// applied when line_baud is known (non-zero) and differs (see Handshake).
  std::uint32_t set_baud = 0;
  /// How long each step waits for its reply before it sends the request again.
  std::chrono::milliseconds step_timeout{1000};
  /// Requests sent per step before the step fails (at least 1).
  int step_tries = 3;
  /// GoToConfig only: while not one byte has come back since the session began (and once
  /// more after the first bytes), the request is sent again this often as well (0: only
  /// every step_timeout). A device that has just
  /// powered on hears nothing but WakeUpAck for its first 0.5 s, so the first GoToConfig
  /// of a reconnect is often lost; this way the next one follows within `silent_retry`
  /// of the window's end instead of a whole `step_timeout` after the first. The step's
  /// budget (step_tries × step_timeout) and its failure are unchanged.
  std::chrono::milliseconds silent_retry{100};
};

/**
 * @brief The output rimud asks for (ARCHITECTURE.md "The way of one sample").
 *
 * PacketCounter, SampleTimeFine in every packet; Acceleration and RateOfTurn at
 * `output_rate_hz` — or, with `high_rate`, AccelerationHR and RateOfTurnHR at `high_rate_hz`;
 * or, with `inertial` = increments, DeltaV and DeltaQ at `output_rate_hz` (the device's
 * coning- and sculling-compensated increments over each output interval; high_rate is not
 * combined with them: the config rejects it, here increments win); StatusWord in every
 * packet. Rates are rounded to whole Hz (validate_rate() first).
 */
std::vector<xbus::OutputSetting> output_settings(double output_rate_hz, bool high_rate, double high_rate_hz,
                                                 xbus::InertialInput inertial = xbus::InertialInput::rates);

/// Nothing when `hz` is a whole number of Hz the protocol can carry (1 … 65534), else the
/// Error saying why not, without a pointer (the caller names the field: the rate is a
/// value, not a struct).
Expected<void> validate_rate(double hz);

/// Nothing when usable, else the Error naming the member at fault ("/set_baud": "12345 has no
/// MTi baud code").
Expected<void> validate(const SessionOptions& options);

/// "PacketCounter@every, Acceleration@100Hz, …" (for logs and errors).
std::string describe(const std::vector<xbus::OutputSetting>& settings);

}  // namespace rimu::session
