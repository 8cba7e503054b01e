#include "drivers/transport/serial_transport.hpp"

#include "drivers/transport/link_reason.hpp"
#include "drivers/transport/tty_ioctl.hpp"
#include "drivers/xbus/messages.hpp"

#include <boost/asio/post.hpp>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <utility>

namespace rimu::transport {
namespace {

/// The termios B-constant for a rate, or 0 when there is none (then BOTHER is used).
speed_t standard_speed(unsigned baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: return 0;
  }
}

/// Closes a descriptor unless released.
class FdGuard {
 public:
  explicit FdGuard(int fd) : fd_(fd) {}
  ~FdGuard() {
    if (fd_ >= 0) ::close(fd_);
  }
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

Error fail(std::string_view what, int err) { return open_error(what, errno_code(err), TransportKind::serial, "/path"); }

/// Raw 8N1 at the configured rate: nothing, or the Error.
Expected<void> configure(int fd, const SerialOptions& o) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    return fail("cannot configure " + o.path + " (tcgetattr)", errno);
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  if (o.rtscts) t.c_cflag |= CRTSCTS;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  const speed_t speed = standard_speed(o.baud);
  if (speed != 0) {
    ::cfsetispeed(&t, speed);
    ::cfsetospeed(&t, speed);
  }
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    return fail("cannot configure " + o.path + " (tcsetattr)", errno);
  }
  if (speed == 0) {
    if (const int err = tty::set_custom_baud(fd, o.baud); err != 0) {
      Error e = fail("cannot set " + std::to_string(o.baud) + " baud on " + o.path + " (TCSETS2)", err);
      if (err == EINVAL) e = Error::at(&o.baud, "/baud", e.message);  // a rate the driver does not take
      return e;
    }
  }
  const unsigned actual = tty::read_baud(fd);
  if (actual != 0 && actual != o.baud) {
    return Error::at(&o.baud, "/baud",
                     o.path + " does not take " + std::to_string(o.baud) + " baud (its driver set " +
                         std::to_string(actual) + ") \u2014 choose a rate the adapter supports");
  }
  return {};
}

}  // namespace

Expected<void> validate(const SerialOptions& o) {
  if (o.path.empty()) return Error::at(&o.path, "/path", "must not be empty");
  if (xbus::baud_code_of_rate(o.baud)) return {};
  return Error::at(&o.baud, "/baud",
                   std::to_string(o.baud) + " is not a rate the MTi-1 supports (" + xbus::baud_rate_list() + ")");
}

std::string describe(const SerialOptions& o) { return "serial:" + o.path + "@" + std::to_string(o.baud); }

Expected<std::unique_ptr<SerialTransport>> open_serial(boost::asio::io_context& io, const SerialOptions& o) {
  FdGuard fd(::open(o.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) return fail("cannot open " + o.path, errno);
  if (::isatty(fd.get()) == 0) return fail("cannot use " + o.path, ENOTTY);
  if (o.exclusive && ::ioctl(fd.get(), TIOCEXCL) != 0) return fail("cannot lock " + o.path + " (TIOCEXCL)", errno);
  if (Expected<void> ok = configure(fd.get(), o); !ok) return ok.error();
  if (o.low_latency) {
    int err = 0;
    switch (tty::set_low_latency(fd.get(), &err)) {
      case tty::LowLatency::set: break;
      case tty::LowLatency::unsupported:
        spdlog::debug("{}: no serial_struct (low-latency flag not applicable)", o.path);
        break;
      case tty::LowLatency::failed:
        spdlog::warn("{}: cannot set ASYNC_LOW_LATENCY: {}", o.path, errno_code(err).message());
        break;
    }
  }
  ::tcflush(fd.get(), TCIOFLUSH);
  boost::asio::posix::stream_descriptor stream(io, fd.release());
  return std::make_unique<SerialTransport>(std::move(stream), describe(o));
}

SerialOpener::SerialOpener(boost::asio::io_context& io, SerialOptions options)
    : io_(io), options_(std::move(options)) {}

void SerialOpener::async_open(OpenHandler handler) {
  Expected<std::unique_ptr<SerialTransport>> serial = open_serial(io_, options_);
  OpenResult result = serial ? OpenResult(std::move(*serial)) : OpenResult(serial.error());
  boost::asio::post(io_, [handler = std::move(handler), result = std::move(result)]() mutable {
    handler(std::move(result));
  });
}

}  // namespace rimu::transport
