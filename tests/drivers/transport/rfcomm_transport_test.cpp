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
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

namespace rimu::transport {
namespace {

TEST(BdAddr, TextIsMostSignificantByteFirstStorageIsReversed) {
  const Expected<BdAddr> a = parse_bdaddr("00:11:22:33:44:55");
  ASSERT_TRUE(a) << a.error().text();
  EXPECT_EQ(a->b, (std::array<std::uint8_t, 6>{0x55, 0x44, 0x33, 0x22, 0x11, 0x00}));
  EXPECT_EQ(to_string(*a), "00:11:22:33:44:55");
  const Expected<BdAddr> b = parse_bdaddr("a4:cf:12:9B:0e:Ff");
  ASSERT_TRUE(b) << b.error().text();
  EXPECT_EQ(b->b, (std::array<std::uint8_t, 6>{0xFF, 0x0E, 0x9B, 0x12, 0xCF, 0xA4}));
  EXPECT_EQ(to_string(*b), "A4:CF:12:9B:0E:FF");
}

TEST(BdAddr, MalformedTextIsRejectedWithTheProblemNamed) {
  const auto rejection = [](const char* text) -> Error {
    const Expected<BdAddr> r = parse_bdaddr(text);
    if (r) return Error{ErrorKind::unavailable, "", "accepted"};  // a kind no rejection has
    return r.error();
  };
  const std::string hint = " (expected six hex pairs like 00:11:22:33:44:55)";
  for (const auto& [text, why] : std::initializer_list<std::pair<const char*, const char*>>{
           {"00:11:22:33:44", "length 14, not 17"},
           {"00:11:22:33:44:5G", "'5G' is not a hex byte"},
           {"00-11-22-33-44-55", "separator '-' is not ':'"},
           {"00:11:22:33:44:55 ", "length 18, not 17"},
           {"", "length 0, not 17"}}) {
    const Error e = rejection(text);
    EXPECT_EQ(e.kind, ErrorKind::invalid) << text;
    EXPECT_EQ(e.pointer, "") << text;  // the caller names where the text came from
    EXPECT_EQ(e.text(), "bad Bluetooth address \"" + std::string(text) + "\": " + why + hint);
  }
}

TEST(SockaddrRc, MatchesTheKernelLayoutByteForByte) {
  const SockaddrRc sa = make_sockaddr_rc(*parse_bdaddr("00:11:22:33:44:55"), 7);
  std::array<unsigned char, sizeof(SockaddrRc)> bytes{};
  std::memcpy(bytes.data(), &sa, sizeof sa);
  ASSERT_EQ(bytes.size(), 10u);
  sa_family_t family = 0;
  std::memcpy(&family, bytes.data(), sizeof family);
  EXPECT_EQ(family, 31);  // AF_BLUETOOTH, in host order like any sa_family_t
  EXPECT_EQ((std::array<unsigned char, 6>{bytes[2], bytes[3], bytes[4], bytes[5], bytes[6], bytes[7]}),
            (std::array<unsigned char, 6>{0x55, 0x44, 0x33, 0x22, 0x11, 0x00}));
  EXPECT_EQ(bytes[8], 7);

  const auto endpoint = rfcomm_endpoint(*parse_bdaddr("00:11:22:33:44:55"), 7);
  EXPECT_EQ(endpoint.size(), sizeof(SockaddrRc));
  EXPECT_EQ(endpoint.protocol().family(), af_bluetooth);
  EXPECT_EQ(endpoint.protocol().protocol(), btproto_rfcomm);
  EXPECT_EQ(std::memcmp(endpoint.data(), &sa, sizeof sa), 0);
}

TEST(RfcommOptions, ValidateAndDescribe) {
  RfcommOptions o;
  EXPECT_TRUE(validate(o));
  EXPECT_EQ(describe(o), "rfcomm:00:11:22:33:44:55@1");
  o.address = "nonsense";
  const Expected<void> bad = validate(o);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, ErrorKind::invalid);
  EXPECT_EQ(bad.error().member, &o.address);  // what a config loader finds the key by
  EXPECT_EQ(bad.error().text(), "/address: " + parse_bdaddr(o.address).error().message);  // one rule
  EXPECT_EQ(bad.error().text().rfind("/address: bad Bluetooth address \"nonsense\": length 8, not 17", 0), 0u)
      << bad.error().text();
}

// Options that skipped validate(): no throw, every open fails with the address's Error.
TEST(RfcommOpener, AMalformedAddressFailsEachOpenAsInvalid) {
  boost::asio::io_context io;
  RfcommOptions o;
  o.address = "00-11-22-33-44-55";
  RfcommOpener opener(io, o);
  EXPECT_EQ(opener.description(), "rfcomm:00-11-22-33-44-55@1");
  for (int round = 0; round < 2; ++round) {
    std::optional<Error> failure;
    opener.async_open([&](OpenResult r) {
      ASSERT_FALSE(r);
      failure = r.error();
    });
    EXPECT_FALSE(failure) << "the handler runs on the io_context, never inline";
    ASSERT_TRUE(test::run_until(io, [&] { return failure.has_value(); }));
    EXPECT_EQ(failure->kind, ErrorKind::invalid);
    EXPECT_EQ(failure->text(), "/address: bad Bluetooth address \"00-11-22-33-44-55\": separator '-' is not ':'"
                               " (expected six hex pairs like 00:11:22:33:44:55)");
  }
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
