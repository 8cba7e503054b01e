#pragma once
// A USB vendor:product id as written in lsusb and udev rules ("2639:0300").
#include "core/expected.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace rimu::hotplug {

/// A USB VID:PID pair.
struct UsbId {
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  friend bool operator==(const UsbId&, const UsbId&) = default;
};

/// The Xsens MTi-1 development kit (FTDI bridge with Xsens' id).
inline constexpr UsbId xsens_mti_devkit{0x2639, 0x0300};

/// Parses "VVVV:PPPP" (1–4 hex digits each, either case); else an Error (kind invalid, no
/// pointer: the caller knows where the text came from) naming the problem ("bad USB id
/// \"2639-0300\": no ':' (expected VID:PID in hex, like 2639:0300)").
Expected<UsbId> parse_usb_id(std::string_view text);

/// "2639:0300" (lower-case, four digits each).
std::string to_string(const UsbId& id);

}  // namespace rimu::hotplug
