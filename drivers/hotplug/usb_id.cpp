#include "drivers/hotplug/usb_id.hpp"

#include <cstdio>
#include <string>

namespace rimu::hotplug {
namespace {

/// 1–4 hex digits → value; -1 when malformed.
long parse_hex16(std::string_view s) {
  if (s.empty() || s.size() > 4) return -1;
  long value = 0;
  for (char c : s) {
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    if (d < 0) return -1;
    value = value * 16 + d;
  }
  return value;
}

}  // namespace

Expected<UsbId> parse_usb_id(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return Error{ErrorKind::invalid, "",
                 "bad USB id \"" + std::string(text) + "\": " + why + " (expected VID:PID in hex, like 2639:0300)"};
  };
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) return bad("no ':'");
  const long vid = parse_hex16(text.substr(0, colon));
  const long pid = parse_hex16(text.substr(colon + 1));
  if (vid < 0) return bad("vendor part is not 1-4 hex digits");
  if (pid < 0) return bad("product part is not 1-4 hex digits");
  return UsbId{static_cast<std::uint16_t>(vid), static_cast<std::uint16_t>(pid)};
}

std::string to_string(const UsbId& id) {
  char text[10];
  std::snprintf(text, sizeof text, "%04x:%04x", id.vendor, id.product);
  return text;
}

}  // namespace rimu::hotplug
