#pragma once
// The steps of the MTi-1 configuration handshake, each one request and its reply.
#include <cstdint>

namespace rimu::session {

/// One request/reply exchange of the handshake, in the order they run.
enum class SessionStep : std::uint8_t {
  go_to_config,              ///< GoToConfig → GoToConfigAck (while the device may stream)
  req_device_id,             ///< ReqDID → DeviceID
  req_product_code,          ///< ReqProductCode → ProductCode
  req_firmware_rev,          ///< ReqFWRev → FirmwareRev
  set_output_configuration,  ///< SetOutputConfiguration → OutputConfiguration (the echo)
  set_baudrate,              ///< SetBaudrate → SetBaudrateAck
  go_to_measurement,         ///< GoToMeasurement → GoToMeasurementAck
};

/// The request's vendor name: "GoToConfig", "ReqDID", …
const char* to_string(SessionStep step);

/// The MID of the step's request.
std::uint8_t request_mid(SessionStep step);

/// The MID of the reply that completes the step.
std::uint8_t reply_mid(SessionStep step);

/// What the step waits for, for messages: "ack", "DeviceID", "OutputConfiguration echo", …
const char* reply_name(SessionStep step);

}  // namespace rimu::session
