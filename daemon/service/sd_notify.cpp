#include "daemon/service/sd_notify.hpp"

#include <spdlog/spdlog.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace rimu::service {

std::uint64_t monotonic_usec() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

SdNotifier SdNotifier::from_environment() {
  const char* value = std::getenv("NOTIFY_SOCKET");
  return SdNotifier(value != nullptr ? std::string(value) : std::string());
}

SdNotifier::SdNotifier(std::string socket_address) : address_(std::move(socket_address)) {}

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

SdNotifier::SdNotifier(SdNotifier&& other) noexcept
    : address_(std::move(other.address_)),
      fd_(std::exchange(other.fd_, -1)),
      last_error_(std::move(other.last_error_)),
      error_logged_(other.error_logged_) {
  other.address_.clear();
}

SdNotifier& SdNotifier::operator=(SdNotifier&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    address_ = std::move(other.address_);
    other.address_.clear();
    fd_ = std::exchange(other.fd_, -1);
    last_error_ = std::move(other.last_error_);
    error_logged_ = other.error_logged_;
  }
  return *this;
}

bool SdNotifier::notify(std::string_view state) {
  if (!enabled()) return true;
  const auto failed = [this](const std::string& what) {
    last_error_ = what;
    if (!error_logged_) {
      spdlog::warn("sd_notify to {}: {}", address_, what);
      error_logged_ = true;
    }
    return false;
  };
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  if (address_.size() >= sizeof sa.sun_path) return failed("socket path too long");
  if (address_[0] != '/' && address_[0] != '@') return failed("not an absolute path or '@' abstract name");
  std::memcpy(sa.sun_path, address_.data(), address_.size());
  socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  if (address_[0] == '@') {
    sa.sun_path[0] = '\0';  // abstract: the name is the bytes after the NUL, not terminated
  } else {
    len += 1;  // include the terminating NUL of a path
  }
  if (fd_ < 0) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return failed(std::string("socket: ") + std::strerror(errno));
  }
  const ssize_t n = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&sa), len);
  if (n < 0) return failed(std::string("sendto: ") + std::strerror(errno));
  if (static_cast<std::size_t>(n) != state.size()) return failed("short send");
  return true;
}

bool SdNotifier::ready(std::string_view status_text) {
  if (status_text.empty()) return notify("READY=1");
  std::string msg = "READY=1\nSTATUS=";
  for (char c : status_text) msg += (c == '\n') ? ' ' : c;
  return notify(msg);
}

bool SdNotifier::status(std::string_view text) {
  std::string msg = "STATUS=";
  for (char c : text) msg += (c == '\n') ? ' ' : c;
  return notify(msg);
}

bool SdNotifier::watchdog() { return notify("WATCHDOG=1"); }

bool SdNotifier::stopping() { return notify("STOPPING=1"); }

bool SdNotifier::reloading() { return reloading(monotonic_usec()); }

bool SdNotifier::reloading(std::uint64_t usec) {
  return notify("RELOADING=1\nMONOTONIC_USEC=" + std::to_string(usec));
}

}  // namespace rimu::service
