#include "drivers/xbus/messages.hpp"

#include <array>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/frame_writer.hpp"

namespace rimu::xbus {
namespace {

struct BaudEntry {
  std::uint8_t code;
  std::uint32_t baud;
};

// Current codes first, so the rate -> code lookup prefers them over the legacy 0x80.
constexpr std::array<BaudEntry, 13> baud_table{{
    {0x0B, 4800},
    {0x09, 9600},
    {0x07, 19200},
    {0x05, 38400},
    {0x04, 57600},
    {0x02, 115200},
    {0x01, 230400},
    {0x00, 460800},
    {0x0A, 921600},
    {0x0C, 2000000},
    {0x0E, 3500000},
    {0x0D, 4000000},
    {0x80, 921600},
}};

std::vector<std::uint8_t> frame_of(std::uint8_t m, std::span<const std::uint8_t> payload = {}) {
  return make_frame(m, payload);
}

}  // namespace

const char* mid_name(std::uint8_t m) {
  switch (m) {
    case mid::req_did: return "ReqDID";
    case mid::device_id: return "DeviceID";
    case mid::init_mt_results: return "InitMTResults";
    case mid::req_configuration: return "ReqConfiguration";
    case mid::configuration: return "Configuration";
    case mid::go_to_measurement: return "GoToMeasurement";
    case mid::go_to_measurement_ack: return "GoToMeasurementAck";
    case mid::req_fw_rev: return "ReqFWRev";
    case mid::firmware_rev: return "FirmwareRev";
    case mid::set_baudrate: return "SetBaudrate";
    case mid::set_baudrate_ack: return "SetBaudrateAck";
    case mid::req_product_code: return "ReqProductCode";
    case mid::product_code: return "ProductCode";
    case mid::req_hardware_version: return "ReqHardwareVersion";
    case mid::hardware_version: return "HardwareVersion";
    case mid::run_self_test: return "RunSelfTest";
    case mid::self_test_results: return "SelfTestResults";
    case mid::set_sync_settings: return "SetSyncSettings";
    case mid::sync_settings: return "SyncSettings";
    case mid::go_to_config: return "GoToConfig";
    case mid::go_to_config_ack: return "GoToConfigAck";
    case mid::req_data: return "ReqData";
    case mid::mtdata2: return "MTData2";
    case mid::wake_up: return "WakeUp";
    case mid::wake_up_ack: return "WakeUpAck";
    case mid::reset: return "Reset";
    case mid::reset_ack: return "ResetAck";
    case mid::error: return "Error";
    case mid::warning: return "Warning";
    case mid::set_option_flags: return "SetOptionFlags";
    case mid::option_flags: return "OptionFlags";
    case mid::set_filter_profile: return "SetFilterProfile";
    case mid::filter_profile: return "FilterProfile";
    case mid::string_output_type: return "SetStringOutputType";
    case mid::string_output_type_ack: return "StringOutputType";
    case mid::reset_orientation: return "ResetOrientation";
    case mid::reset_orientation_ack: return "ResetOrientationAck";
    case mid::set_output_configuration: return "SetOutputConfiguration";
    case mid::output_configuration: return "OutputConfiguration";
    default: return nullptr;
  }
}

const char* error_meaning(std::uint8_t code) {
  switch (code) {
    case 3: return "invalid period";
    case 4: return "invalid message";
    case 30: return "timer overflow";
    case 32: return "invalid baud rate";
    case 33: return "invalid parameter";
    case 40: return "device error";
    case 41: return "data overflow: the baud rate is too low for the configured output";
    case 42: return "buffer overflow";
    case 43: return "external trigger error";
    case 53: return "output-configuration error";
    default: return nullptr;
  }
}

Expected<ErrorReply> decode_error(std::span<const std::uint8_t> payload) {
  if (payload.empty()) return DecodeError("Error message without a code");
  return ErrorReply{payload[0], error_meaning(payload[0])};
}

std::optional<std::uint32_t> baud_rate_of_code(std::uint8_t code) {
  for (const BaudEntry& e : baud_table) {
    if (e.code == code) return e.baud;
  }
  return std::nullopt;
}

std::optional<std::uint8_t> baud_code_of_rate(std::uint32_t baud) {
  for (const BaudEntry& e : baud_table) {
    if (e.baud == baud) return e.code;
  }
  return std::nullopt;
}

std::string baud_rate_list() {
  std::string list;
  for (const BaudEntry& e : baud_table) {
    if (e.code == 0x80) continue;  // legacy 921600, listed once
    list += (list.empty() ? "" : ", ") + std::to_string(e.baud);
  }
  return list;
}

Expected<BaudrateReply> decode_baudrate(std::span<const std::uint8_t> payload) {
  if (payload.size() != 1) {
    return DecodeError::format("baud rate payload is %zu bytes, expected 1", payload.size());
  }
  return BaudrateReply{payload[0], baud_rate_of_code(payload[0])};
}

std::vector<std::uint8_t> encode_output_configuration(std::span<const OutputSetting> settings) {
  std::vector<std::uint8_t> p(settings.size() * 4);
  for (std::size_t i = 0; i < settings.size(); ++i) {
    store_be16(&p[4 * i], settings[i].xdi);
    store_be16(&p[4 * i + 2], settings[i].frequency);
  }
  return p;
}

Expected<std::vector<OutputSetting>> decode_output_configuration(
    std::span<const std::uint8_t> payload) {
  if (payload.size() % 4 != 0) {
    return DecodeError::format("output configuration payload is %zu bytes, not a multiple of 4",
                               payload.size());
  }
  std::vector<OutputSetting> out(payload.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].xdi = load_be16(&payload[4 * i]);
    out[i].frequency = load_be16(&payload[4 * i + 2]);
  }
  return out;
}

Expected<std::uint64_t> decode_device_id(std::span<const std::uint8_t> payload) {
  if (payload.size() == 4) return std::uint64_t{load_be32(payload.data())};
  if (payload.size() == 8) return load_be64(payload.data());
  return DecodeError::format("DeviceID payload is %zu bytes, expected 4 or 8", payload.size());
}

Expected<std::string> decode_product_code(std::span<const std::uint8_t> payload) {
  std::size_t n = payload.size();
  while (n > 0 && (payload[n - 1] == ' ' || payload[n - 1] == '\0')) --n;
  std::string s;
  s.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t c = payload[i];
    if (c < 0x20 || c > 0x7E) {
      return DecodeError::format("ProductCode byte %zu (0x%02X) is not printable ASCII", i, c);
    }
    s.push_back(static_cast<char>(c));
  }
  return s;
}

Expected<FirmwareRevision> decode_firmware_revision(std::span<const std::uint8_t> payload) {
  if (payload.size() != 3 && payload.size() != 11) {
    return DecodeError::format("FirmwareRev payload is %zu bytes, expected 3 or 11",
                               payload.size());
  }
  FirmwareRevision r;
  r.major = payload[0];
  r.minor = payload[1];
  r.revision = payload[2];
  if (payload.size() == 11) {
    r.build = load_be32(&payload[3]);
    r.svn = load_be32(&payload[7]);
  }
  return r;
}

std::vector<std::uint8_t> make_go_to_config() { return frame_of(mid::go_to_config); }
std::vector<std::uint8_t> make_go_to_measurement() { return frame_of(mid::go_to_measurement); }
std::vector<std::uint8_t> make_req_did() { return frame_of(mid::req_did); }
std::vector<std::uint8_t> make_req_product_code() { return frame_of(mid::req_product_code); }
std::vector<std::uint8_t> make_req_fw_rev() { return frame_of(mid::req_fw_rev); }
std::vector<std::uint8_t> make_req_baudrate() { return frame_of(mid::set_baudrate); }

std::vector<std::uint8_t> make_set_baudrate_code(std::uint8_t code) {
  const std::uint8_t p[1] = {code};
  return frame_of(mid::set_baudrate, p);
}

std::optional<std::vector<std::uint8_t>> make_set_baudrate(std::uint32_t baud) {
  const auto code = baud_code_of_rate(baud);
  if (!code) return std::nullopt;
  return make_set_baudrate_code(*code);
}

std::vector<std::uint8_t> make_req_output_configuration() {
  return frame_of(mid::set_output_configuration);
}

std::vector<std::uint8_t> make_set_output_configuration(std::span<const OutputSetting> settings) {
  return frame_of(mid::set_output_configuration, encode_output_configuration(settings));
}

std::vector<std::uint8_t> make_reset() { return frame_of(mid::reset); }
std::vector<std::uint8_t> make_wake_up_ack() { return frame_of(mid::wake_up_ack); }
std::vector<std::uint8_t> make_ack(std::uint8_t request_mid) { return frame_of(ack_mid(request_mid)); }
std::vector<std::uint8_t> make_wake_up() { return frame_of(mid::wake_up); }

std::vector<std::uint8_t> make_error(std::uint8_t code) {
  const std::uint8_t p[1] = {code};
  return frame_of(mid::error, p);
}

std::vector<std::uint8_t> make_device_id(std::uint32_t id) {
  std::uint8_t p[4];
  store_be32(p, id);
  return frame_of(mid::device_id, p);
}

std::vector<std::uint8_t> make_product_code(std::string_view code) {
  std::vector<std::uint8_t> p(code.begin(), code.end());
  return frame_of(mid::product_code, p);
}

std::vector<std::uint8_t> make_firmware_revision(const FirmwareRevision& rev) {
  std::vector<std::uint8_t> p{rev.major, rev.minor, rev.revision};
  if (rev.build || rev.svn) {
    p.resize(11);
    store_be32(&p[3], rev.build.value_or(0));
    store_be32(&p[7], rev.svn.value_or(0));
  }
  return frame_of(mid::firmware_rev, p);
}

std::vector<std::uint8_t> make_baudrate_reply(std::uint8_t code) {
  const std::uint8_t p[1] = {code};
  return frame_of(mid::set_baudrate_ack, p);
}

std::vector<std::uint8_t> make_output_configuration(std::span<const OutputSetting> settings) {
  return frame_of(mid::output_configuration, encode_output_configuration(settings));
}

}  // namespace rimu::xbus
