#include "drivers/reed/modem_reed_source.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>

namespace rimu::reed {
namespace {

extern "C" void rimu_modem_wake_handler(int) {}

void install_wake_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_handler = rimu_modem_wake_handler;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: the blocking ioctl returns EINTR
    ::sigaction(modem_wake_signal(), &sa, nullptr);
  });
}

std::string wait_error(const std::string& port, int err) {
  std::string text = "modem-line reed source: TIOCMIWAIT on " + port + " failed: " + std::strerror(err);
  if (err == ENOTTY || err == EINVAL) {
    text += " \u2014 this port reports no modem-status interrupts (pseudo-terminals and some USB "
            "adapters cannot); use a UART or an FTDI/PL2303-class adapter, or the GPIO or bridge source";
  } else if (err == EIO) {
    text += " \u2014 the port hung up: was the adapter unplugged?";
  }
  return text;
}

}  // namespace

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int modem_wake_signal() { return SIGRTMIN + 4; }

ModemReedSource::ModemReedSource(const ModemOptions& options, ReedCallbacks callbacks)
    : ModemReedSource(std::make_unique<TtyModemPort>(options.path), options.line, options.invert,
                      std::move(callbacks)) {}

ModemReedSource::ModemReedSource(std::unique_ptr<ModemPort> port, ModemLine line, bool invert,
                                 ReedCallbacks callbacks, std::function<std::int64_t()> clock)
    : port_(std::move(port)), line_(line), invert_(invert), callbacks_(std::move(callbacks)), clock_(std::move(clock)) {
  install_wake_handler();
  thread_ = std::thread([this] { run(); });
}

ModemReedSource::~ModemReedSource() { stop(); }

void ModemReedSource::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  // The signal may land just before the thread enters the ioctl: repeat until it leaves.
  while (running_.load()) {
    ::pthread_kill(thread_.native_handle(), modem_wake_signal());
    for (int i = 0; i < 20 && running_.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::microseconds(250));
    }
  }
  thread_.join();
}

void ModemReedSource::run() {
  sigset_t wake;
  sigemptyset(&wake);
  sigaddset(&wake, modem_wake_signal());
  ::pthread_sigmask(SIG_UNBLOCK, &wake, nullptr);

  const int bit = modem_line_bit(line_);
  const auto fail = [this](const std::string& reason) {
    if (!stopping_.load() && callbacks_.on_error) callbacks_.on_error(reason);
    running_ = false;
  };
  int bits = 0;
  if (const int err = port_->get_lines(bits); err != 0) {
    fail("modem-line reed source: TIOCMGET on " + port_->name() + " failed: " + std::strerror(err) +
         (err == ENOTTY || err == EINVAL ? " \u2014 this port has no modem status lines" : ""));
    return;
  }
  ModemEdgeDetector detector((bits & bit) != 0, port_->transitions(line_), invert_);
  while (!stopping_.load()) {
    const int err = port_->wait_change(bit);
    if (stopping_.load()) break;
    if (err == EINTR) continue;
    if (err != 0) {
      fail(wait_error(port_->name(), err));
      return;
    }
    const std::int64_t t = clock_();
    if (const int gerr = port_->get_lines(bits); gerr != 0) {
      fail("modem-line reed source: TIOCMGET on " + port_->name() + " failed: " + std::strerror(gerr));
      return;
    }
    if (auto edge = detector.on_wake((bits & bit) != 0, t, port_->transitions(line_))) {
      if (callbacks_.on_edge) callbacks_.on_edge(*edge);
    }
  }
  running_ = false;
}

}  // namespace rimu::reed
