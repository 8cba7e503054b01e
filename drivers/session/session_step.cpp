#include "drivers/session/session_step.hpp"

#include "drivers/xbus/messages.hpp"

namespace rimu::session {

const char* to_string(SessionStep step) { return xbus::mid_name(request_mid(step)); }

std::uint8_t request_mid(SessionStep step) {
  switch (step) {
    case SessionStep::go_to_config: return xbus::mid::go_to_config;
    case SessionStep::req_device_id: return xbus::mid::req_did;
    case SessionStep::req_product_code: return xbus::mid::req_product_code;
    case SessionStep::req_firmware_rev: return xbus::mid::req_fw_rev;
    case SessionStep::set_output_configuration: return xbus::mid::set_output_configuration;
    case SessionStep::set_baudrate: return xbus::mid::set_baudrate;
    case SessionStep::go_to_measurement: return xbus::mid::go_to_measurement;
  }
  return xbus::mid::go_to_config;
}

std::uint8_t reply_mid(SessionStep step) { return xbus::ack_mid(request_mid(step)); }

const char* reply_name(SessionStep step) {
  switch (step) {
    case SessionStep::req_device_id: return "DeviceID reply";
    case SessionStep::req_product_code: return "ProductCode reply";
    case SessionStep::req_firmware_rev: return "FirmwareRev reply";
    case SessionStep::set_output_configuration: return "OutputConfiguration echo";
    default: return "ack";
  }
}

}  // namespace rimu::session
