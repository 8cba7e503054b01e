// The serial transport against real pseudo-terminals (the test holds the master side).
#include "drivers/transport/serial_transport.hpp"
#include "drivers/transport/tty_ioctl.hpp"
#include "tests/drivers/transport/test_support.hpp"

#include <gtest/gtest.h>

#include <boost/asio/error.hpp>

#include <linux/capability.h>
#include <sys/stat.h>
#include <termios.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

namespace rimu::transport {
namespace {

using test::Pty;

SerialOptions options_for(const std::string& path, unsigned baud = 115200) {
  SerialOptions o;
  o.path = path;
  o.baud = baud;
  return o;
}

TEST(SerialTransport, OpensRaw8N1AndBytesFlowBothWays) {
  Pty pty;
  boost::asio::io_context io;
  auto opened = open_serial(io, options_for(pty.slave()));
  ASSERT_TRUE(opened) << opened.error().text();
  std::unique_ptr<SerialTransport> serial = std::move(*opened);
  EXPECT_EQ(serial->description(), "serial:" + pty.slave() + "@115200");

  termios t{};
  ASSERT_EQ(::tcgetattr(serial->native_handle(), &t), 0);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_NE(t.c_cflag & CLOCAL, 0u);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(t.c_iflag & (IXON | ICRNL | INLCR), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B115200));

  // Device → host: binary bytes, including the ones a cooked tty would eat.
  const std::string from_device("\xFA\xFF\x36\x03\x0D\x0A\x11\x13\x00\x7F", 10);
  pty.write(from_device);
  std::string received;
  std::vector<std::byte> buffer(64);
  std::function<void()> read_more = [&] {
    serial->async_read_some(buffer, [&](const boost::system::error_code& ec, std::size_t n) {
      ASSERT_FALSE(ec) << ec.message();
      received.append(reinterpret_cast<const char*>(buffer.data()), n);
      if (received.size() < from_device.size()) read_more();
    });
  };
  read_more();
  ASSERT_TRUE(test::run_until(io, [&] { return received.size() >= from_device.size(); }));
  EXPECT_EQ(received, from_device);

  // Host → device.
  const std::string to_device("\xFA\xFF\x30\x00\xD1", 5);
  bool written = false;
  serial->async_write(std::as_bytes(std::span(to_device)), [&](const boost::system::error_code& ec, std::size_t n) {
    EXPECT_FALSE(ec);
    EXPECT_EQ(n, to_device.size());
    written = true;
  });
  ASSERT_TRUE(test::run_until(io, [&] { return written; }));
  EXPECT_EQ(pty.read(to_device.size()), to_device);
}

TEST(SerialTransport, AcceptsHighAndNonStandardBaudRates) {
  for (unsigned baud : {921600u, 2000000u, 250000u /* no B-constant: BOTHER via TCSETS2 */}) {
    Pty pty;
    boost::asio::io_context io;
    auto serial = open_serial(io, options_for(pty.slave(), baud));
    ASSERT_TRUE(serial) << baud << ": " << serial.error().text();
    EXPECT_EQ(tty::read_baud((*serial)->native_handle()), baud);
  }
}

TEST(SerialTransport, ExclusiveOpenMakesASecondOpenFailWithEbusy) {
  Pty pty;
  boost::asio::io_context io;
  auto first = open_serial(io, options_for(pty.slave()));
  ASSERT_TRUE(first) << first.error().text();
  // CAP_SYS_ADMIN bypasses TIOCEXCL: shed it for the second open as an ordinary user would be.
  test::ScopedCapabilityDrop unprivileged{CAP_SYS_ADMIN};
  auto second = open_serial(io, options_for(pty.slave()));
  ASSERT_FALSE(second);
  const Error& e = second.error();
  EXPECT_EQ(e.kind, ErrorKind::unavailable);  // it may come back: the Reconnector retries
  EXPECT_EQ(e.pointer, "");
  EXPECT_EQ(e.message.rfind("cannot open " + pty.slave() + ": " + std::strerror(EBUSY) + " \u2014 another program holds the port", 0), 0u)
      << e.message;
}

TEST(SerialTransport, MissingDeviceSaysWhatToCheck) {
  boost::asio::io_context io;
  const auto opened = open_serial(io, options_for("/dev/ttyUSB-rimu-missing"));
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().kind, ErrorKind::unavailable);
  EXPECT_EQ(opened.error().message.rfind("cannot open /dev/ttyUSB-rimu-missing: No such file or directory \u2014 is the device "
                                 "plugged in",
                                 0),
            0u)
      << opened.error().message;
}

TEST(SerialTransport, PermissionDeniedPointsAtTheDialoutGroup) {
  Pty pty;
  ASSERT_EQ(::chmod(pty.slave().c_str(), 0), 0);
  test::ScopedCapabilityDrop unprivileged{CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER};
  boost::asio::io_context io;
  const auto opened = open_serial(io, options_for(pty.slave()));
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().kind, ErrorKind::unavailable);
  EXPECT_NE(opened.error().message.find("Permission denied \u2014 is the user in the dialout group"), std::string::npos)
      << opened.error().message;
}

TEST(SerialTransport, NotATtyIsRefused) {
  boost::asio::io_context io;
  const auto opened = open_serial(io, options_for("/dev/null"));
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().kind, ErrorKind::invalid);  // the option is wrong, not the world
  EXPECT_EQ(opened.error().pointer, "/path");
  EXPECT_EQ(opened.error().message, std::string("cannot use /dev/null: ") + std::strerror(ENOTTY) +
                                        " \u2014 this is not a serial port");
}

TEST(SerialOptions, ValidateKnowsTheMtiRates) {
  SerialOptions o;
  EXPECT_TRUE(validate(o));
  for (unsigned baud : {4800u, 115200u, 921600u, 2000000u, 4000000u}) {
    o.baud = baud;
    EXPECT_TRUE(validate(o)) << baud;
  }
  o.baud = 12345;
  EXPECT_EQ(validate(o).error().text().rfind("/baud: 12345 is not a rate the MTi-1 supports (4800, ", 0), 0u) << validate(o).error().text();
  o = {};
  o.path.clear();
  EXPECT_EQ(validate(o).error().text(), "/path: must not be empty");
}

}  // namespace
}  // namespace rimu::transport
