// Choosing the transport from the device section, and the failure sentences.
#include "drivers/transport/link_reason.hpp"
#include "drivers/transport/transport_options.hpp"

#include <gtest/gtest.h>

#include <boost/asio/error.hpp>

#include <cerrno>

namespace rimu::transport {
namespace {

TEST(TransportOptions, KindsParseAndValidatePrefixesTheSection) {
  EXPECT_EQ(parse_transport_kind("serial"), TransportKind::serial);
  EXPECT_EQ(parse_transport_kind("rfcomm"), TransportKind::rfcomm);
  EXPECT_EQ(parse_transport_kind("tcp"), TransportKind::tcp);
  EXPECT_FALSE(parse_transport_kind("usb").has_value());
  TransportOptions o;
  EXPECT_TRUE(validate(o));
  o.serial.baud = 1;
  EXPECT_EQ(validate(o).error().text().rfind("/serial/baud: 1 is not", 0), 0u);
  EXPECT_EQ(validate(o).error().member, &o.serial.baud);
  o.kind = TransportKind::tcp;  // the serial section is not checked when not used
  EXPECT_TRUE(validate(o));
  o.kind = TransportKind::rfcomm;  // the rules the schema cannot hold: the address's form
  o.rfcomm.address = "00:11";
  EXPECT_EQ(validate(o).error().text().rfind("/rfcomm/address: bad Bluetooth address \"00:11\"", 0), 0u)
      << validate(o).error().text();
}

TEST(TransportOptions, MakeOpenerDescribesTheChosenLink) {
  boost::asio::io_context io;
  TransportOptions o;
  EXPECT_EQ(make_opener(io, o)->description(), "serial:/dev/ttyUSB0@115200");
  EXPECT_EQ(make_opener(io, o)->kind(), TransportKind::serial);  // what a failure's hint is chosen by
  o.kind = TransportKind::tcp;
  EXPECT_EQ(make_opener(io, o)->description(), "tcp:127.0.0.1:4001");
  EXPECT_EQ(make_opener(io, o)->kind(), TransportKind::tcp);
  o.kind = TransportKind::rfcomm;
  EXPECT_EQ(make_opener(io, o)->description(), "rfcomm:00:11:22:33:44:55@1");
  EXPECT_EQ(make_opener(io, o)->kind(), TransportKind::rfcomm);
}

TEST(LinkReason, SaysWhatToCheck) {
  EXPECT_EQ(failure_reason("cannot open /dev/ttyUSB0", errno_code(EACCES), TransportKind::serial),
            "cannot open /dev/ttyUSB0: Permission denied \u2014 is the user in the dialout group (ls -l the device)?");
  EXPECT_EQ(failure_reason("x", errno_code(EINVAL), TransportKind::serial), "x: Invalid argument");
  EXPECT_NE(failure_hint(boost::asio::error::eof, TransportKind::tcp).find("closed the connection"), std::string::npos);
  EXPECT_NE(failure_hint(errno_code(EHOSTDOWN), TransportKind::rfcomm).find("in range"), std::string::npos);
}

}  // namespace
}  // namespace rimu::transport
