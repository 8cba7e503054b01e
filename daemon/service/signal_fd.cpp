#include "daemon/service/signal_fd.hpp"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace rimu::service {

std::optional<ServiceSignal> classify(int signo) {
  if (signo == SIGTERM || signo == SIGINT) return ServiceSignal::stop;
  if (signo == SIGHUP) return ServiceSignal::reload;
  return std::nullopt;
}

std::vector<int> SignalFd::default_signals() { return {SIGTERM, SIGINT, SIGHUP}; }

SignalFd::SignalFd(std::vector<int> signals) : signals_(std::move(signals)) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals_) sigaddset(&set, s);
  if (const int rc = ::pthread_sigmask(SIG_BLOCK, &set, &old_mask_); rc != 0) {
    throw std::system_error(rc, std::generic_category(), "pthread_sigmask");
  }
  restore_ = true;
  fd_ = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    throw std::system_error(err, std::generic_category(), "signalfd");
  }
}

SignalFd::~SignalFd() {
  if (restore_) {
    // Signals that arrived meanwhile stay pending until unblocked: drain them first so
    // restoring the mask does not deliver a stale SIGTERM.
    while (fd_ >= 0 && read()) {
    }
    ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  if (fd_ >= 0) ::close(fd_);
}

std::optional<int> SignalFd::read() {
  signalfd_siginfo info{};
  for (;;) {
    const ssize_t n = ::read(fd_, &info, sizeof info);
    if (n == static_cast<ssize_t>(sizeof info)) return static_cast<int>(info.ssi_signo);
    if (n < 0 && errno == EINTR) continue;
    return std::nullopt;
  }
}

}  // namespace rimu::service
