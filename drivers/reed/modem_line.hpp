#pragma once
// Which modem status line of a serial port carries the reed switch.
#include <optional>
#include <string>
#include <string_view>

namespace rimu::reed {

/// A modem status input: CTS, DSR, DCD or RI.
enum class ModemLine { cts, dsr, dcd, ri };

const char* to_string(ModemLine line);
/// "cts" | "dsr" | "dcd" | "ri" (case-insensitive); nullopt otherwise.
std::optional<ModemLine> parse_modem_line(std::string_view text);
/// The TIOCM_* bit of the line (TIOCM_CTS, TIOCM_DSR, TIOCM_CD, TIOCM_RI).
int modem_line_bit(ModemLine line);

/// Options of the modem-line reed source (config section reed.modem).
struct ModemOptions {
  /// The serial port whose status line is watched. If it is also the data port, set
  /// device.serial.exclusive to false (or the second open fails with EBUSY).
  std::string path = "/dev/ttyS0";
  ModemLine line = ModemLine::dcd;
  /// The switch is closed while the line is *not* asserted.
  bool invert = false;
};


}  // namespace rimu::reed
