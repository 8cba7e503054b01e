#include "drivers/transport/tty_ioctl.hpp"

// Kernel definitions only: struct termios2, BOTHER, TCSETS2 and serial_struct.
#include <asm/termbits.h>
#include <linux/serial.h>
#include <sys/ioctl.h>

#include <cerrno>

namespace rimu::transport::tty {

int set_custom_baud(int fd, unsigned baud) {
  struct termios2 t {};
  if (::ioctl(fd, TCGETS2, &t) != 0) {
    return errno;
  }
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= static_cast<tcflag_t>(BOTHER | (BOTHER << IBSHIFT));
  t.c_ispeed = baud;
  t.c_ospeed = baud;
  if (::ioctl(fd, TCSETS2, &t) != 0) {
    return errno;
  }
  return 0;
}

unsigned read_baud(int fd) {
  struct termios2 t {};
  if (::ioctl(fd, TCGETS2, &t) != 0) {
    return 0;
  }
  return t.c_ospeed;
}

LowLatency set_low_latency(int fd, int* err) {
  struct serial_struct s {};
  if (::ioctl(fd, TIOCGSERIAL, &s) != 0) {
    if (errno == ENOTTY || errno == EINVAL) {
      return LowLatency::unsupported;
    }
    if (err != nullptr) *err = errno;
    return LowLatency::failed;
  }
  if ((s.flags & ASYNC_LOW_LATENCY) != 0) {
    return LowLatency::set;
  }
  s.flags |= ASYNC_LOW_LATENCY;
  if (::ioctl(fd, TIOCSSERIAL, &s) != 0) {
    if (errno == ENOTTY || errno == EINVAL) {
      return LowLatency::unsupported;
    }
    if (err != nullptr) *err = errno;
    return LowLatency::failed;
  }
  return LowLatency::set;
}

}  // namespace rimu::transport::tty
