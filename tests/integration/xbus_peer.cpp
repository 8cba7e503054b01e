#include "tests/integration/xbus_peer.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <functional>
#include <stdexcept>

#include "drivers/transport/tty_ioctl.hpp"
#include "drivers/xbus/messages.hpp"

namespace rimu::test {

std::size_t count_of(const std::vector<ReceivedFrame>& frames, std::uint8_t mid) {
  std::size_t n = 0;
  for (const ReceivedFrame& f : frames) n += f.mid == mid ? 1 : 0;
  return n;
}

std::unique_ptr<XbusPeer> XbusPeer::open_pty(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return nullptr;
  termios t{};
  if (::tcgetattr(fd, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(fd, TCSANOW, &t);
  }
  return std::unique_ptr<XbusPeer>(new XbusPeer(fd));
}

std::unique_ptr<XbusPeer> XbusPeer::connect_tcp(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return nullptr;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return nullptr;
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  return std::unique_ptr<XbusPeer>(new XbusPeer(fd));
}

XbusPeer::~XbusPeer() { ::close(fd_); }

void XbusPeer::send(const std::vector<std::uint8_t>& bytes) const {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      throw std::runtime_error("peer write failed");
    }
  }
}

void XbusPeer::pump(std::chrono::steady_clock::time_point deadline, std::vector<ReceivedFrame>& out,
                    const std::function<bool(const ReceivedFrame&)>& stop) {
  for (;;) {
    while (!queued_.empty()) {
      ReceivedFrame f = std::move(queued_.front());
      queued_.erase(queued_.begin());
      const bool done = stop && stop(f);
      out.push_back(std::move(f));
      if (done) return;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || closed_) return;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    std::array<std::uint8_t, 8192> buf{};
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      closed_ = true;
      continue;
    }
    if (n < 0) continue;
    parser_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), [&](const xbus::Frame& f) {
      queued_.push_back({f.mid, std::vector<std::uint8_t>(f.payload.begin(), f.payload.end())});
    });
  }
}

std::vector<ReceivedFrame> XbusPeer::read_for(std::chrono::milliseconds duration) {
  std::vector<ReceivedFrame> out;
  pump(std::chrono::steady_clock::now() + duration, out, nullptr);
  return out;
}

std::optional<ReceivedFrame> XbusPeer::read_until(std::uint8_t mid, std::chrono::milliseconds timeout,
                                                  std::vector<ReceivedFrame>* before, bool or_error) {
  std::vector<ReceivedFrame> out;
  bool found = false;
  pump(std::chrono::steady_clock::now() + timeout, out, [&](const ReceivedFrame& f) {
    found = f.mid == mid || (or_error && f.mid == xbus::mid::error);
    return found;
  });
  if (!found) {
    if (before != nullptr) before->insert(before->end(), out.begin(), out.end());
    return std::nullopt;
  }
  ReceivedFrame last = std::move(out.back());
  out.pop_back();
  if (before != nullptr) before->insert(before->end(), out.begin(), out.end());
  return last;
}

std::vector<ReceivedFrame> XbusPeer::read_until_count(std::uint8_t mid, std::size_t count,
                                                     std::chrono::milliseconds timeout) {
  std::size_t seen = 0;
  std::vector<ReceivedFrame> out;
  if (count == 0) return out;
  pump(std::chrono::steady_clock::now() + timeout, out, [&](const ReceivedFrame& f) {
    if (f.mid == mid) ++seen;
    return seen >= count;
  });
  return out;
}

std::vector<ReceivedFrame> XbusPeer::read_until_done(
    const std::function<bool(const std::vector<ReceivedFrame>&)>& done, std::chrono::milliseconds timeout) {
  std::vector<ReceivedFrame> out;
  if (done(out)) return out;
  std::vector<ReceivedFrame> seen;
  pump(std::chrono::steady_clock::now() + timeout, out, [&](const ReceivedFrame& f) {
    seen.push_back(f);
    return done(seen);
  });
  return out;
}

bool XbusPeer::set_baud(std::uint32_t baud) const { return transport::tty::set_custom_baud(fd_, baud) == 0; }

std::size_t XbusPeer::pending_bytes() const {
  int n = 0;
  if (::ioctl(fd_, TIOCINQ, &n) != 0 || n < 0) return 0;
  return static_cast<std::size_t>(n);
}

std::optional<ReceivedFrame> XbusPeer::request(const std::vector<std::uint8_t>& frame, std::uint8_t reply_mid,
                                               std::chrono::milliseconds timeout) {
  send(frame);
  return read_until(reply_mid, timeout);
}

}  // namespace rimu::test
