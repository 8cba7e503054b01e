#pragma once
// The system calls of the modem-line reed source behind an interface, so that its thread
// and edge logic run against a scripted port in tests.
#include "drivers/reed/modem_line.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace rimu::reed {

/// A serial port's modem status lines.
class ModemPort {
 public:
  virtual ~ModemPort() = default;
  ModemPort() = default;
  ModemPort(const ModemPort&) = delete;
  ModemPort& operator=(const ModemPort&) = delete;

  /// Blocks until one of the lines in `mask` (TIOCM_* bits) changes. 0 or an errno value
  /// (EINTR when a signal interrupted it).
  virtual int wait_change(int mask) = 0;
  /// The TIOCM_* bits now. 0 or an errno value.
  virtual int get_lines(int& bits) = 0;
  /// The driver's count of transitions of `line` (TIOCGICOUNT), nullopt when unsupported.
  virtual std::optional<std::uint32_t> transitions(ModemLine line) = 0;
  /// The port's name for messages.
  virtual std::string name() const = 0;
};

/// A real tty: TIOCMIWAIT, TIOCMGET, TIOCGICOUNT. The port is opened non-blocking with
/// CLOCAL set, so that a DCD change never hangs the tty up.
class TtyModemPort : public ModemPort {
 public:
  /// Opens `path`; throws std::system_error with what to check when it cannot.
  explicit TtyModemPort(const std::string& path);
  ~TtyModemPort() override;

  int wait_change(int mask) override;
  int get_lines(int& bits) override;
  std::optional<std::uint32_t> transitions(ModemLine line) override;
  std::string name() const override { return path_; }
  int fd() const { return fd_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace rimu::reed
