#pragma once
// Which rate the serial line to the MTi-1 runs at, through SetBaudrate switches.
#include <cstdint>
#include <string>

#include "drivers/session/session_result.hpp"

namespace rimu {

/**
 * @brief The rate rimud opens the serial line at, through SetBaudrate switches
 * (device.set_baud) — pure bookkeeping, DeviceLink does the reopening.
 *
 * - Sessions run at line_baud() and ask for set_baud() (SessionOptions); a session that ends
 *   with Outcome::reopen_needed is followed by a reopen at the new rate (switched()).
 * - A session that does not hear the device (GoToConfig timeout) at a switched rate falls
 *   back to the configured rate; at the configured rate it tries set_baud (the device may
 *   still be at the rate an earlier rimud switched it to).
 * - A device that answers SetBaudrate with an Error, or acks `max_switches` switches in a
 *   row without ever measuring after them, is not asked to switch again (no reopen loop).
 * - Links that are not a serial line (tcp, rfcomm) have no rate: set_baud() is 0.
 */
class LineRate {
 public:
  static constexpr int max_switches = 2;

  LineRate(std::uint32_t configured_baud, std::uint32_t set_baud, bool serial);

  /// The rate to open the line at (0: not a serial line).
  std::uint32_t line_baud() const { return line_baud_; }
  /// SessionOptions::set_baud for the next session (0: no switch).
  std::uint32_t set_baud() const { return set_baud_; }
  /// The device acked SetBaudrate to `baud`: true → reopen the line at line_baud() now;
  /// false → do not, `why` says why.
  bool switched(std::uint32_t baud, std::string& why);
  /// A session ended in measurement (or passive).
  void measuring() { switches_ = 0; }
  /// A session failed; returns what changed for the log ("" when nothing did).
  std::string failed(const session::SessionError& error);

 private:
  std::uint32_t configured_;
  std::uint32_t wanted_;  ///< device.set_baud
  std::uint32_t line_baud_;
  std::uint32_t set_baud_;
  int switches_ = 0;  ///< acked switches since the last session that measured
};

}  // namespace rimu
