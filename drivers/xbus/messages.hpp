#pragma once
// Xbus control messages: MIDs, request builders, reply encoders and decoders (XBUS.md).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/xbus/expected.hpp"
#include "drivers/xbus/frame.hpp"

namespace rimu::xbus {

/// Message identifiers (request / reply pairs as in XBUS.md, plus ones seen in captures).
namespace mid {
inline constexpr std::uint8_t req_did = 0x00;
inline constexpr std::uint8_t device_id = 0x01;
inline constexpr std::uint8_t init_mt_results = 0x03;
inline constexpr std::uint8_t req_configuration = 0x0C;
inline constexpr std::uint8_t configuration = 0x0D;
inline constexpr std::uint8_t go_to_measurement = 0x10;
inline constexpr std::uint8_t go_to_measurement_ack = 0x11;
inline constexpr std::uint8_t req_fw_rev = 0x12;
inline constexpr std::uint8_t firmware_rev = 0x13;
inline constexpr std::uint8_t set_baudrate = 0x18;      ///< empty payload: ReqBaudrate
inline constexpr std::uint8_t set_baudrate_ack = 0x19;  ///< with the code when requested
inline constexpr std::uint8_t req_product_code = 0x1C;
inline constexpr std::uint8_t product_code = 0x1D;
inline constexpr std::uint8_t req_hardware_version = 0x1E;
inline constexpr std::uint8_t hardware_version = 0x1F;
inline constexpr std::uint8_t run_self_test = 0x24;
inline constexpr std::uint8_t self_test_results = 0x25;
inline constexpr std::uint8_t set_sync_settings = 0x2C;  ///< empty payload: ReqSyncSettings
inline constexpr std::uint8_t sync_settings = 0x2D;
inline constexpr std::uint8_t go_to_config = 0x30;
inline constexpr std::uint8_t go_to_config_ack = 0x31;
inline constexpr std::uint8_t req_data = 0x34;
inline constexpr std::uint8_t mtdata2 = 0x36;
inline constexpr std::uint8_t wake_up = 0x3E;
inline constexpr std::uint8_t wake_up_ack = 0x3F;
inline constexpr std::uint8_t reset = 0x40;
inline constexpr std::uint8_t reset_ack = 0x41;
inline constexpr std::uint8_t error = 0x42;
inline constexpr std::uint8_t warning = 0x43;
inline constexpr std::uint8_t set_option_flags = 0x48;
inline constexpr std::uint8_t option_flags = 0x49;
inline constexpr std::uint8_t set_filter_profile = 0x64;
inline constexpr std::uint8_t filter_profile = 0x65;
inline constexpr std::uint8_t string_output_type = 0x8E;
inline constexpr std::uint8_t string_output_type_ack = 0x8F;
inline constexpr std::uint8_t reset_orientation = 0xA4;
inline constexpr std::uint8_t reset_orientation_ack = 0xA5;
inline constexpr std::uint8_t set_output_configuration = 0xC0;  ///< empty: ReqOutputConfiguration
inline constexpr std::uint8_t output_configuration = 0xC1;
}  // namespace mid

/// The vendor name of a MID ("MTData2", "GoToConfigAck", ...), or nullptr if unknown.
const char* mid_name(std::uint8_t m);

/// The reply MID of a request (request MID + 1 for every pair in XBUS.md).
constexpr std::uint8_t ack_mid(std::uint8_t request) {
  return static_cast<std::uint8_t>(request + 1);
}

// ---- error codes ------------------------------------------------------------------------

/// The meaning of an Error (0x42) code, or nullptr if unknown.
const char* error_meaning(std::uint8_t code);

/// A decoded Error message.
struct ErrorReply {
  std::uint8_t code = 0;
  const char* meaning = nullptr;  ///< error_meaning(code); nullptr if unknown
};

/// Decodes an Error payload (1 byte; longer payloads keep the first byte).
Expected<ErrorReply> decode_error(std::span<const std::uint8_t> payload);

// ---- baud rates --------------------------------------------------------------------------

/// The baud rate of a SetBaudrate code (0x80 = legacy 921600), or nullopt if unknown.
std::optional<std::uint32_t> baud_rate_of_code(std::uint8_t code);

/// The code of a baud rate (921600 -> 0x0A, the current code), or nullopt if unsupported.
/// The one rule of which line rates an MTi takes (device.serial.baud, device.set_baud,
/// rimu-sim --baud).
std::optional<std::uint8_t> baud_code_of_rate(std::uint32_t baud);

/// Every rate that has a code, for messages: "4800, 9600, …, 4000000".
std::string baud_rate_list();

/// A decoded baud rate reply (SetBaudrateAck with payload, i.e. the ReqBaudrate answer).
struct BaudrateReply {
  std::uint8_t code = 0;
  std::optional<std::uint32_t> baud;  ///< nullopt for an unknown code
};

/// Decodes the 1-byte baud rate payload.
Expected<BaudrateReply> decode_baudrate(std::span<const std::uint8_t> payload);

// ---- output configuration ----------------------------------------------------------------

inline constexpr std::uint16_t every_packet = 0xFFFF;  ///< frequency value: in every packet

/// One (XDI, output frequency) entry of Req/SetOutputConfiguration.
struct OutputSetting {
  std::uint16_t xdi = 0;
  std::uint16_t frequency = every_packet;  ///< Hz; 0xFFFF (or 0) = every packet

  friend bool operator==(const OutputSetting&, const OutputSetting&) = default;
};

/// The payload of SetOutputConfiguration / OutputConfiguration: (XDI u16, freq u16)*.
std::vector<std::uint8_t> encode_output_configuration(std::span<const OutputSetting> settings);

/// Decodes an output configuration payload (an error unless its size is a multiple of 4).
Expected<std::vector<OutputSetting>> decode_output_configuration(
    std::span<const std::uint8_t> payload);

// ---- identity replies -------------------------------------------------------------------

/// Decodes DeviceID (4 bytes on the MTi 1-series, 8 on newer devices).
Expected<std::uint64_t> decode_device_id(std::span<const std::uint8_t> payload);

/// Decodes ProductCode: ASCII, trailing spaces and NULs removed.
Expected<std::string> decode_product_code(std::span<const std::uint8_t> payload);

/// FirmwareRev: major.minor.revision, and (11-byte form) build number and SVN revision.
struct FirmwareRevision {
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t revision = 0;
  std::optional<std::uint32_t> build;  ///< absent in the 3-byte form
  std::optional<std::uint32_t> svn;    ///< absent in the 3-byte form

  friend bool operator==(const FirmwareRevision&, const FirmwareRevision&) = default;
};

/// Decodes FirmwareRev (3 or 11 bytes).
Expected<FirmwareRevision> decode_firmware_revision(std::span<const std::uint8_t> payload);

// ---- host -> device requests (complete frames) -------------------------------------------

std::vector<std::uint8_t> make_go_to_config();
std::vector<std::uint8_t> make_go_to_measurement();
std::vector<std::uint8_t> make_req_did();
std::vector<std::uint8_t> make_req_product_code();
std::vector<std::uint8_t> make_req_fw_rev();
std::vector<std::uint8_t> make_req_baudrate();
/// SetBaudrate with a raw code (e.g. 0x80, the legacy 921600 code).
std::vector<std::uint8_t> make_set_baudrate_code(std::uint8_t code);
/// SetBaudrate for a rate; nullopt when the rate has no code.
std::optional<std::vector<std::uint8_t>> make_set_baudrate(std::uint32_t baud);
std::vector<std::uint8_t> make_req_output_configuration();
std::vector<std::uint8_t> make_set_output_configuration(std::span<const OutputSetting> settings);
std::vector<std::uint8_t> make_reset();
/// The host's answer to the device's WakeUp (stops it from entering measurement).
std::vector<std::uint8_t> make_wake_up_ack();

// ---- device -> host replies (complete frames; for the simulator and tests) ----------------

std::vector<std::uint8_t> make_ack(std::uint8_t request_mid);  ///< empty reply to a request
std::vector<std::uint8_t> make_wake_up();
std::vector<std::uint8_t> make_error(std::uint8_t code);
std::vector<std::uint8_t> make_device_id(std::uint32_t id);
std::vector<std::uint8_t> make_product_code(std::string_view code);
std::vector<std::uint8_t> make_firmware_revision(const FirmwareRevision& rev);
std::vector<std::uint8_t> make_baudrate_reply(std::uint8_t code);
std::vector<std::uint8_t> make_output_configuration(std::span<const OutputSetting> settings);

}  // namespace rimu::xbus
