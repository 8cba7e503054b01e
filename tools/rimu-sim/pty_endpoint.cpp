#include "tools/rimu-sim/pty_endpoint.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/inotify.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "drivers/transport/tty_ioctl.hpp"

namespace rimu::sim {
namespace {

std::string os_error(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Raw 8-bit mode, no echo, no line discipline processing.
bool make_raw(int fd) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return false;
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  return ::tcsetattr(fd, TCSANOW, &t) == 0;
}

/// Points `link` at `target`, replacing a symlink already there (never another file).
bool place_link(const std::string& target, const std::string& link, std::string& error) {
  struct stat st{};
  if (::lstat(link.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    error = link + " exists and is not a symlink (not replacing it)";
    return false;
  }
  const std::string tmp = link + ".rimu-sim." + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) {
    error = os_error("cannot create the link " + link);
    return false;
  }
  if (::rename(tmp.c_str(), link.c_str()) != 0) {
    error = os_error("cannot create the link " + link);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<PtyEndpoint> PtyEndpoint::create(const std::string& link_path, std::string& error) {
  std::unique_ptr<PtyEndpoint> p(new PtyEndpoint());
  p->master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (p->master_ < 0 || ::grantpt(p->master_) != 0 || ::unlockpt(p->master_) != 0) {
    error = os_error("cannot create a pseudo-terminal");
    return nullptr;
  }
  std::array<char, 128> name{};
  if (::ptsname_r(p->master_, name.data(), name.size()) != 0) {
    error = os_error("cannot name the pseudo-terminal");
    return nullptr;
  }
  p->slave_ = name.data();
  p->keeper_ = ::open(p->slave_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (p->keeper_ < 0 || !make_raw(p->keeper_)) {
    error = os_error("cannot set up " + p->slave_);
    return nullptr;
  }
  p->inotify_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (p->inotify_ < 0 || ::inotify_add_watch(p->inotify_, p->slave_.c_str(), IN_OPEN | IN_CLOSE) < 0) {
    error = os_error("cannot watch " + p->slave_ + " (inotify)");
    return nullptr;
  }
  if (!place_link(p->slave_, link_path, error)) return nullptr;
  p->link_ = link_path;
  return p;
}

PtyEndpoint::~PtyEndpoint() {
  if (!link_.empty()) {
    std::array<char, 256> target{};
    const ssize_t n = ::readlink(link_.c_str(), target.data(), target.size() - 1);
    if (n > 0 && std::string(target.data(), static_cast<std::size_t>(n)) == slave_) ::unlink(link_.c_str());
  }
  for (int fd : {inotify_, keeper_, master_}) {
    if (fd >= 0) ::close(fd);
  }
}

void PtyEndpoint::add_waits(std::vector<pollfd>& fds, bool want_write) const {
  fds.push_back({inotify_, POLLIN, 0});
  const short events = static_cast<short>(POLLIN | (want_write && connected() ? POLLOUT : 0));
  fds.push_back({master_, events, 0});
}

LinkEvent PtyEndpoint::service(std::span<const pollfd> fds, std::vector<std::uint8_t>& in) {
  LinkEvent event = LinkEvent::none;
  if (fds.size() >= 1 && (fds[0].revents & POLLIN) != 0) {
    const bool before = connected();
    alignas(inotify_event) std::array<char, 4096> buf{};
    for (;;) {
      const ssize_t n = ::read(inotify_, buf.data(), buf.size());
      if (n <= 0) break;
      for (ssize_t at = 0; at < n;) {
        inotify_event ev{};
        std::memcpy(&ev, buf.data() + at, sizeof ev);
        if ((ev.mask & IN_OPEN) != 0) ++readers_;
        if ((ev.mask & IN_CLOSE) != 0 && readers_ > 0) --readers_;
        at += static_cast<ssize_t>(sizeof(inotify_event) + ev.len);
      }
    }
    if (!before && connected()) event = LinkEvent::connected;
    if (before && !connected()) {
      release_reader_state();
      event = LinkEvent::disconnected;
    }
  }
  if (fds.size() >= 2 && (fds[1].revents & POLLIN) != 0) {
    std::array<std::uint8_t, 4096> buf{};
    for (;;) {
      const ssize_t n = ::read(master_, buf.data(), buf.size());
      if (n <= 0) break;
      in.insert(in.end(), buf.begin(), buf.begin() + n);
    }
  }
  return event;
}

std::ptrdiff_t PtyEndpoint::write_some(std::span<const std::uint8_t> bytes) {
  const ssize_t n = ::write(master_, bytes.data(), bytes.size());
  if (n >= 0) return n;
  return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? 0 : -1;
}

void PtyEndpoint::disconnect() {
  readers_ = 0;
  release_reader_state();
}

void PtyEndpoint::release_reader_state() {
  ::tcflush(keeper_, TCIFLUSH);     // what the last reader left unread
  ::ioctl(keeper_, TIOCNXCL);       // its exclusive lock, if it took one
  make_raw(keeper_);                // and whatever mode it set
  if (idle_baud_ != 0) transport::tty::set_custom_baud(keeper_, idle_baud_);  // and its rate
}

std::optional<std::uint32_t> PtyEndpoint::reader_baud() const {
  const std::uint32_t b = transport::tty::read_baud(keeper_);
  if (b == 0) return std::nullopt;
  return b;
}

void PtyEndpoint::set_idle_baud(std::uint32_t baud) {
  idle_baud_ = baud;
  if (!connected()) transport::tty::set_custom_baud(keeper_, baud);
}

std::string PtyEndpoint::describe() const { return "pty " + link_ + " -> " + slave_; }

}  // namespace rimu::sim
