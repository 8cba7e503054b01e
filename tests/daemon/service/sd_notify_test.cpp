// sd_notify spoken to a real AF_UNIX datagram socket standing in for systemd's.
#include "daemon/service/sd_notify.hpp"

#include <gtest/gtest.h>

#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace rimu::service {
namespace {

/// A bound datagram socket like the service manager's NOTIFY_SOCKET.
class NotifyListener {
 public:
  /// `name` is a path, or "@..." for the abstract namespace.
  explicit NotifyListener(const std::string& name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    std::memcpy(sa.sun_path, name.data(), name.size());
    auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    if (name[0] == '@') {
      sa.sun_path[0] = '\0';
    } else {
      len += 1;
    }
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&sa), len) == 0;
  }
  ~NotifyListener() { ::close(fd_); }
  bool bound() const { return bound_; }
  /// The next datagram ("" after a 10 s timeout that only catches hangs).
  std::string receive() const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 10000) != 1) return {};
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
};

std::filesystem::path temp_dir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "rimu-notify-XXXXXX").string();
  EXPECT_NE(::mkdtemp(tmpl.data()), nullptr);
  return tmpl;
}

TEST(SdNotify, MessagesArriveInOrderOnAPathSocket) {
  const auto dir = temp_dir();
  const std::string path = (dir / "notify").string();
  NotifyListener listener(path);
  ASSERT_TRUE(listener.bound());
  ASSERT_EQ(::setenv("NOTIFY_SOCKET", path.c_str(), 1), 0);
  SdNotifier notifier = SdNotifier::from_environment();
  ::unsetenv("NOTIFY_SOCKET");
  ASSERT_TRUE(notifier.enabled());
  EXPECT_EQ(notifier.address(), path);

  EXPECT_TRUE(notifier.status("connecting to serial:/dev/ttyUSB0@115200"));
  EXPECT_TRUE(notifier.ready("streaming\n100 Hz"));
  EXPECT_TRUE(notifier.watchdog());
  EXPECT_TRUE(notifier.reloading(123456789));
  EXPECT_TRUE(notifier.ready());
  EXPECT_TRUE(notifier.stopping());

  EXPECT_EQ(listener.receive(), "STATUS=connecting to serial:/dev/ttyUSB0@115200");
  EXPECT_EQ(listener.receive(), "READY=1\nSTATUS=streaming 100 Hz");
  EXPECT_EQ(listener.receive(), "WATCHDOG=1");
  EXPECT_EQ(listener.receive(), "RELOADING=1\nMONOTONIC_USEC=123456789");
  EXPECT_EQ(listener.receive(), "READY=1");
  EXPECT_EQ(listener.receive(), "STOPPING=1");
  std::filesystem::remove_all(dir);
}

TEST(SdNotify, AbstractNamespaceSocket) {
  const std::string name = "@rimu-test-notify-" + std::to_string(::getpid());
  NotifyListener listener(name);
  ASSERT_TRUE(listener.bound());
  SdNotifier notifier(name);
  const std::uint64_t before = monotonic_usec();
  EXPECT_TRUE(notifier.reloading());
  const std::string msg = listener.receive();
  ASSERT_EQ(msg.rfind("RELOADING=1\nMONOTONIC_USEC=", 0), 0u) << msg;
  const std::uint64_t usec = std::stoull(msg.substr(std::strlen("RELOADING=1\nMONOTONIC_USEC=")));
  EXPECT_GE(usec, before);
  EXPECT_LE(usec, monotonic_usec());
}

TEST(SdNotify, WithoutNotifySocketEverythingIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  SdNotifier notifier = SdNotifier::from_environment();
  EXPECT_FALSE(notifier.enabled());
  EXPECT_TRUE(notifier.ready());
  EXPECT_TRUE(notifier.watchdog());
}

TEST(SdNotify, ANonexistentSocketFailsAndSaysWhy) {
  SdNotifier notifier("/nonexistent-rimu-dir/notify");
  EXPECT_FALSE(notifier.ready());
  EXPECT_NE(notifier.last_error().find("sendto"), std::string::npos) << notifier.last_error();
  SdNotifier relative("relative/path");
  EXPECT_FALSE(relative.ready());
  EXPECT_NE(relative.last_error().find("absolute"), std::string::npos);
}

}  // namespace
}  // namespace rimu::service
