#pragma once
// What a device session ends with: the device's identity and state, or the step that failed
// with a sentence saying what to check.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/session/session_step.hpp"
#include "drivers/xbus/messages.hpp"

namespace rimu::session {

/// What the handshake read from the device.
struct DeviceInfo {
  std::uint64_t device_id = 0;       ///< DeviceID (0x0E3xxxxx style on an MTi-1)
  std::string product_code;          ///< "MTi-1-8A7G6"
  xbus::FirmwareRevision firmware;   ///< FirmwareRev as sent
  std::vector<xbus::OutputSetting> output;  ///< the output configuration the device echoed

  /// "0E300123" (8 hex digits, 16 for an 8-byte id).
  std::string device_id_hex() const;
  /// "1.2.3" or "1.2.3 build 45 rev 6789".
  std::string firmware_text() const;
  /// "MTi-1-8A7G6 id 0E300123 firmware 1.2.3" for the log.
  std::string summary() const;
};

/// How a failed session failed.
enum class FailureKind : std::uint8_t {
  timeout,       ///< no reply after every try
  device_error,  ///< the device answered with Error (0x42)
  bad_reply,     ///< a reply that does not decode
  wrong_echo,    ///< the OutputConfiguration echo differs from the request
  device_reset,  ///< the device kept restarting (WakeUp) during the handshake
  link,          ///< the link failed or closed (adapter only)
};

/// The failure: the step, the kind and the full message for the log and `status`.
struct SessionError {
  SessionStep step = SessionStep::go_to_config;
  FailureKind kind = FailureKind::timeout;
  std::optional<std::uint8_t> device_error;  ///< the Error code for device_error
  /// "<Step>: <what happened> — <what to check>", e.g. "GoToConfig: no ack after 3 tries of
  /// 1.0 s — is the device powered and at 115200 baud? is anything else holding the port?"
  std::string message;
};

/// How the session ended.
enum class Outcome : std::uint8_t {
  running,        ///< not ended yet
  passive,        ///< configure: false — nothing was sent; the stream is whatever the device sends
  measuring,      ///< configured; the device is back in measurement with the new output
  reopen_needed,  ///< configured and told to switch baud: the device waits in config state at
                  ///< `reopen_baud`; reopen the line at that rate and run a session again
                  ///< (with line_baud = reopen_baud, which then ends in measuring)
  failed,         ///< see `error`
};

const char* to_string(Outcome outcome);

/// The end of a session.
struct SessionResult {
  Outcome outcome = Outcome::running;
  DeviceInfo device;                  ///< filled for measuring and reopen_needed
  std::uint32_t reopen_baud = 0;      ///< for reopen_needed
  std::optional<SessionError> error;  ///< for failed
  std::uint32_t mtdata2_skipped = 0;  ///< MTData2 frames that arrived during the handshake

  bool ok() const { return outcome == Outcome::passive || outcome == Outcome::measuring ||
                           outcome == Outcome::reopen_needed; }
};

}  // namespace rimu::session
