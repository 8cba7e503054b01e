// "host:port" parsing of publish.control and publish.destinations.
#include <gtest/gtest.h>

#include "daemon/publish/host_port.hpp"
#include "daemon/publish/publish_settings.hpp"

namespace rimu::publish {
namespace {

TEST(HostPort, LiteralsOfBothFamilies) {
  const auto a = *resolve_udp_endpoint("127.0.0.1:47830");
  EXPECT_EQ(a.address().to_string(), "127.0.0.1");
  EXPECT_EQ(a.port(), 47830);
  const auto b = *resolve_udp_endpoint("[::1]:9");
  EXPECT_TRUE(b.address().is_v6());
  EXPECT_EQ(b.port(), 9);
  EXPECT_EQ(to_string(b), "[::1]:9");
  EXPECT_EQ(to_string(a), "127.0.0.1:47830");
  EXPECT_TRUE(resolve_udp_endpoint("239.1.2.3:5000")->address().is_multicast());
  const auto local = resolve_udp_endpoint("localhost:5000");
  ASSERT_TRUE(local) << local.error().text();
  EXPECT_EQ(local->port(), 5000);
}

TEST(HostPort, BadTexts) {
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", ":80", "[::1:80", "[::1]80",
                          "::1:80", "127.0.0.1:8x", "no.such.host.invalid:80", "300.1.1.1:47830", "1.2.3:80",
                          "[nowhere]:80"}) {
    const auto r = resolve_udp_endpoint(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().pointer, "") << bad;
    // The text is quoted in the message.
    EXPECT_EQ(r.error().message.rfind(std::string("\"").append(bad).append("\": "), 0), 0u) << r.error().message;
  }
}

TEST(HostPort, WrongTextIsInvalidAnUnknownHostUnavailable) {
  const auto wrong = resolve_udp_endpoint("nowhere");
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().kind, ErrorKind::invalid);
  EXPECT_EQ(wrong.error().text(), "\"nowhere\": expected HOST:PORT");
  const auto unknown = resolve_udp_endpoint("no.such.host.invalid:80");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().kind, ErrorKind::unavailable);
  EXPECT_EQ(unknown.error().text().rfind("\"no.such.host.invalid:80\": cannot resolve no.such.host.invalid", 0), 0u)
      << unknown.error().text();
}

/// check_host_port's message, "" when it accepts the text.
std::string check_message(std::string_view text) {
  const Expected<void> ok = net::check_host_port(text);
  return ok ? std::string() : ok.error().message;
}

TEST(HostPort, ValidateSaysWhatIsWrongWithoutResolving) {
  EXPECT_EQ(check_message("nowhere"), "\"nowhere\": expected HOST:PORT");
  EXPECT_EQ(check_message("localhost:99999"), "\"localhost:99999\": port must be 1-65535");
  EXPECT_EQ(check_message("300.1.1.1:47830"),
            "\"300.1.1.1:47830\": 300.1.1.1 is not an IPv4 address (a.b.c.d, each 0-255)");
  EXPECT_EQ(check_message("no.such.host.invalid:80"), "");  // only the world can tell
  EXPECT_EQ(check_message("[::1]:9"), "");
  EXPECT_EQ(check_message("239.1.2.3:5000"), "");
  // The start says the same (resolve_udp_endpoint checks first).
  const auto r = resolve_udp_endpoint("300.1.1.1:47830");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().text(), check_message("300.1.1.1:47830"));
}

TEST(PublishSettings, FromTheDefaults) {
  const Expected<PublishSettings> r = PublishSettings::from_options({});
  ASSERT_TRUE(r) << r.error().text();
  const PublishSettings& s = *r;
  EXPECT_EQ(to_string(s.control), "127.0.0.1:47830");
  EXPECT_EQ(s.allow.size(), 2u);
  EXPECT_EQ(s.max_subscribers, 32u);
  EXPECT_EQ(s.destination_streams, StreamSet::all());
}

TEST(PublishSettings, ErrorsNameThePointer) {
  config::PublishOptions o;
  o.control = "nowhere";
  const Expected<PublishSettings> control = PublishSettings::from_options(o);
  ASSERT_FALSE(control);
  EXPECT_EQ(control.error().kind, ErrorKind::invalid);
  EXPECT_EQ(control.error().pointer, "/publish/control");
  EXPECT_EQ(control.error().text(), "/publish/control: \"nowhere\": expected HOST:PORT");
}

TEST(PublishSettings, WhatOnlyTheWorldRefusesNamesItsIndex) {
  config::PublishOptions o;
  o.destinations = {"127.0.0.1:5000", "no.such.host.invalid:5000"};
  const Expected<PublishSettings> d = PublishSettings::from_options(o);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().kind, ErrorKind::unavailable);
  EXPECT_EQ(d.error().pointer, "/publish/destinations/1");
  EXPECT_EQ(d.error().text().rfind("/publish/destinations/1: \"no.such.host.invalid:5000\": cannot resolve ", 0), 0u)
      << d.error().text();
  o.destinations.clear();
  o.destination_streams = {"status", "nonsense"};
  const Expected<PublishSettings> st = PublishSettings::from_options(o);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().kind, ErrorKind::invalid);
  EXPECT_EQ(st.error().text(), "/publish/destination_streams/1: unknown stream");
}

}  // namespace
}  // namespace rimu::publish
