#include "drivers/reed/modem_port.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace rimu::reed {

TtyModemPort::TtyModemPort(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    std::string hint;
    if (err == EACCES || err == EPERM) hint = " \u2014 is the user in the dialout group?";
    if (err == ENOENT) hint = " \u2014 is the adapter plugged in and the path right?";
    if (err == EBUSY) hint = " \u2014 the port is open exclusively (the data port? set device.serial.exclusive false)";
    throw std::system_error(err, std::generic_category(), "cannot open modem-line port " + path + hint);
  }
  if (::isatty(fd_) == 0) {
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(ENOTTY, std::generic_category(), path + " is not a serial port");
  }
  termios t{};
  if (::tcgetattr(fd_, &t) == 0 && (t.c_cflag & CLOCAL) == 0) {
    t.c_cflag |= CLOCAL;
    ::tcsetattr(fd_, TCSANOW, &t);
  }
}

TtyModemPort::~TtyModemPort() {
  if (fd_ >= 0) ::close(fd_);
}

int TtyModemPort::wait_change(int mask) {
  return ::ioctl(fd_, TIOCMIWAIT, mask) == 0 ? 0 : errno;
}

int TtyModemPort::get_lines(int& bits) {
  return ::ioctl(fd_, TIOCMGET, &bits) == 0 ? 0 : errno;
}

std::optional<std::uint32_t> TtyModemPort::transitions(ModemLine line) {
  serial_icounter_struct c{};
  if (::ioctl(fd_, TIOCGICOUNT, &c) != 0) return std::nullopt;
  switch (line) {
    case ModemLine::cts: return static_cast<std::uint32_t>(c.cts);
    case ModemLine::dsr: return static_cast<std::uint32_t>(c.dsr);
    case ModemLine::dcd: return static_cast<std::uint32_t>(c.dcd);
    case ModemLine::ri: return static_cast<std::uint32_t>(c.rng);
  }
  return std::nullopt;
}

}  // namespace rimu::reed
