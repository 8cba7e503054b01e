// RFCOMM: the address text and the kernel's socket-address layout as pure tests, and a
// clean failure on this machine, which has no Bluetooth.
#include "drivers/transport/bluetooth_address.hpp"
#include "drivers/transport/reconnector.hpp"
#include "drivers/transport/rfcomm_transport.hpp"
#include "tests/drivers/transport/test_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

namespace rimu::transport {
namespace {

TEST(BdAddr, TextIsMostSignificantByteFirstStorageIsReversed) {
  const BdAddr a = parse_bdaddr("00:11:22:33:44:55");
  EXPECT_EQ(a.b, (std::array<std::uint8_t, 6>{0x55, 0x44, 0x33, 0x22, 0x11, 0x00}));
  EXPECT_EQ(to_string(a), "00:11:22:33:44:55");
  const BdAddr b = parse_bdaddr("a4:cf:12:9B:0e:Ff");
  EXPECT_EQ(b.b, (std::array<std::uint8_t, 6>{0xFF, 0x0E, 0x9B, 0x12, 0xCF, 0xA4}));
  EXPECT_EQ(to_string(b), "A4:CF:12:9B:0E:FF");
}

TEST(BdAddr, MalformedTextIsRejectedWithTheProblemNamed) {
  const auto message = [](const char* text) {
    try {
      (void)parse_bdaddr(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("00:11:22:33:44").find("length 14, not 17"), std::string::npos);
  EXPECT_NE(message("00:11:22:33:44:5G").find("'5G' is not a hex byte"), std::string::npos);
  EXPECT_NE(message("00-11-22-33-44-55").find("separator '-' is not ':'"), std::string::npos);
  EXPECT_NE(message("00:11:22:33:44:55 ").find("length 18"), std::string::npos);
  EXPECT_NE(message("").find("expected six hex pairs like 00:11:22:33:44:55"), std::string::npos);
}

TEST(SockaddrRc, MatchesTheKernelLayoutByteForByte) {
  const SockaddrRc sa = make_sockaddr_rc(parse_bdaddr("00:11:22:33:44:55"), 7);
  std::array<unsigned char, sizeof(SockaddrRc)> bytes{};
  std::memcpy(bytes.data(), &sa, sizeof sa);
  ASSERT_EQ(bytes.size(), 10u);
  sa_family_t family = 0;
  std::memcpy(&family, bytes.data(), sizeof family);
  EXPECT_EQ(family, 31);  // AF_BLUETOOTH, in host order like any sa_family_t
  EXPECT_EQ((std::array<unsigned char, 6>{bytes[2], bytes[3], bytes[4], bytes[5], bytes[6], bytes[7]}),
            (std::array<unsigned char, 6>{0x55, 0x44, 0x33, 0x22, 0x11, 0x00}));
  EXPECT_EQ(bytes[8], 7);

  const auto endpoint = rfcomm_endpoint(parse_bdaddr("00:11:22:33:44:55"), 7);
  EXPECT_EQ(endpoint.size(), sizeof(SockaddrRc));
  EXPECT_EQ(endpoint.protocol().family(), af_bluetooth);
  EXPECT_EQ(endpoint.protocol().protocol(), btproto_rfcomm);
  EXPECT_EQ(std::memcmp(endpoint.data(), &sa, sizeof sa), 0);
}

TEST(RfcommOptions, ValidateAndDescribe) {
  RfcommOptions o;
  EXPECT_TRUE(validate(o));
  EXPECT_EQ(describe(o), "rfcomm:00:11:22:33:44:55@1");
  o.channel = 31;
  EXPECT_EQ(validate(o).error().text(), "/channel: must be 1-30");
  o = {};
  o.address = "nonsense";
  EXPECT_EQ(validate(o).error().text().rfind("/address: bad Bluetooth address \"nonsense\"", 0), 0u) << validate(o).error().text();
  boost::asio::io_context io;
  EXPECT_THROW(RfcommOpener(io, o), std::invalid_argument);
}

TEST(RfcommTransport, WithoutBluetoothTheOpenFailsWithAClearReason) {
  boost::asio::io_context io;
  RfcommOptions o;
  o.connect_timeout = std::chrono::milliseconds(2000);
  RfcommOpener opener(io, o);
  std::optional<Error> failure;
  opener.async_open([&](OpenResult r) {
    ASSERT_FALSE(r);
    failure = r.error();
  });
  ASSERT_TRUE(test::run_until(io, [&] { return failure.has_value(); }));
  EXPECT_EQ(failure->kind, ErrorKind::unavailable);
  const std::string& reason = failure->message;
  const std::string no_family = std::strerror(EAFNOSUPPORT);
  if (reason.find(no_family) != std::string::npos) {
    // This machine: the kernel has no AF_BLUETOOTH at all.
    EXPECT_EQ(reason.rfind("cannot create a Bluetooth RFCOMM socket for 00:11:22:33:44:55@1: " + no_family, 0), 0u)
        << reason;
    EXPECT_NE(reason.find("is there an adapter"), std::string::npos) << reason;
  } else {
    // A machine with Bluetooth support but no such device: the connect fails instead.
    EXPECT_NE(reason.find("Bluetooth"), std::string::npos) << reason;
  }
}

TEST(RfcommTransport, TheReconnectorGivesUpCleanlyWithoutBluetooth) {
  boost::asio::io_context io;
  ReconnectOptions ro;
  ro.backoff.initial = std::chrono::milliseconds(1);
  ro.backoff.max = std::chrono::milliseconds(2);
  ro.backoff.max_retries = 1;
  RfcommOptions o;
  o.connect_timeout = std::chrono::milliseconds(2000);
  std::string gave_up;
  LinkCallbacks cb;
  cb.on_give_up = [&](const std::string& r) { gave_up = r; };
  Reconnector reconnector(io, std::make_unique<RfcommOpener>(io, o), ro, cb);
  reconnector.start();
  ASSERT_TRUE(test::run_until(io, [&] { return !gave_up.empty(); }));
  EXPECT_EQ(reconnector.state(), LinkState::gave_up);
}

}  // namespace
}  // namespace rimu::transport
