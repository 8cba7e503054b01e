#include "tools/rimu-sim/line_speed.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

namespace rimu::sim {

std::uint32_t read_line_speed(int fd) {
  struct termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return 0;
  return t.c_ospeed;
}

bool write_line_speed(int fd, std::uint32_t baud) {
  struct termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  t.c_ispeed = baud;
  t.c_ospeed = baud;
  return ::ioctl(fd, TCSETS2, &t) == 0;
}

}  // namespace rimu::sim
