#pragma once
// Helpers of the transport tests: a pseudo-terminal, a temp dir, running an io_context
// until a condition holds, and dropping a capability in the calling thread.
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include <fcntl.h>
#include <poll.h>
#include <linux/capability.h>
#include <stdlib.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace rimu::test {

/// A pseudo-terminal; the test holds the master side, the code under test opens slave().
class Pty {
 public:
  Pty() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) throw std::runtime_error("posix_openpt");
    char name[128];
    if (::ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("ptsname_r");
    slave_ = name;
  }
  ~Pty() { close_master(); }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  int master() const { return master_; }
  const std::string& slave() const { return slave_; }
  void close_master() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  /// Writes all of `text` to the master.
  void write(const std::string& text) const {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(master_, text.data() + done, text.size() - done);
      if (n <= 0) throw std::runtime_error("pty write");
      done += static_cast<std::size_t>(n);
    }
  }
  /// Reads exactly `n` bytes from the master (each wait bounded by a 10 s poll).
  std::string read(std::size_t n) const {
    std::string out;
    while (out.size() < n) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 10000) != 1) throw std::runtime_error("pty read timeout");
      char buf[256];
      const ssize_t got = ::read(master_, buf, std::min(sizeof buf, n - out.size()));
      if (got <= 0) throw std::runtime_error("pty read");
      out.append(buf, static_cast<std::size_t>(got));
    }
    return out;
  }

 private:
  int master_ = -1;
  std::string slave_;
};

/// A fresh directory under /tmp, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "rimu-test-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Runs `io` until `done()` or the (generous, hang-catching) timeout; returns done().
inline bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  // A previous run may have left the context stopped (out of work when its guard went).
  io.restart();
  auto guard = boost::asio::make_work_guard(io);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.run_for(std::chrono::milliseconds(5));
  }
  return done();
}

/// Removes a capability from the calling thread's effective set while in scope (root in
/// a container bypasses TIOCEXCL and file modes otherwise).
class ScopedCapabilityDrop {
 public:
  explicit ScopedCapabilityDrop(std::initializer_list<int> caps) {
    header_.version = _LINUX_CAPABILITY_VERSION_3;
    header_.pid = 0;
    if (::syscall(SYS_capget, &header_, saved_) != 0) return;
    __user_cap_data_struct reduced[2] = {saved_[0], saved_[1]};
    for (int cap : caps) reduced[cap / 32].effective &= ~(1u << (cap % 32));
    active_ = ::syscall(SYS_capset, &header_, reduced) == 0;
  }
  ~ScopedCapabilityDrop() {
    if (active_) ::syscall(SYS_capset, &header_, saved_);
  }
  ScopedCapabilityDrop(const ScopedCapabilityDrop&) = delete;
  ScopedCapabilityDrop& operator=(const ScopedCapabilityDrop&) = delete;

 private:
  __user_cap_header_struct header_{};
  __user_cap_data_struct saved_[2]{};
  bool active_ = false;
};

}  // namespace rimu::test
