// "host:port" parsing of publish.control and publish.destinations.
#include <gtest/gtest.h>

#include "daemon/publish/host_port.hpp"
#include "daemon/publish/publish_settings.hpp"

namespace rimu::publish {
namespace {

TEST(HostPort, LiteralsOfBothFamilies) {
  const auto a = resolve_udp_endpoint("127.0.0.1:47830");
  EXPECT_EQ(a.address().to_string(), "127.0.0.1");
  EXPECT_EQ(a.port(), 47830);
  const auto b = resolve_udp_endpoint("[::1]:9");
  EXPECT_TRUE(b.address().is_v6());
  EXPECT_EQ(b.port(), 9);
  EXPECT_EQ(to_string(b), "[::1]:9");
  EXPECT_EQ(to_string(a), "127.0.0.1:47830");
  EXPECT_TRUE(resolve_udp_endpoint("239.1.2.3:5000").address().is_multicast());
  EXPECT_EQ(resolve_udp_endpoint("localhost:5000").port(), 5000);
}

TEST(HostPort, BadTexts) {
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", ":80", "[::1:80", "[::1]80",
                          "::1:80", "127.0.0.1:8x", "no.such.host.invalid:80", "300.1.1.1:47830", "1.2.3:80",
                          "[nowhere]:80"})
    EXPECT_THROW(resolve_udp_endpoint(bad), std::invalid_argument) << bad;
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
  try {
    resolve_udp_endpoint("300.1.1.1:47830");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), check_message("300.1.1.1:47830"));
  }
}

TEST(PublishSettings, FromTheDefaults) {
  const PublishSettings s = PublishSettings::from_options({});
  EXPECT_EQ(to_string(s.control), "127.0.0.1:47830");
  EXPECT_EQ(s.allow.size(), 2u);
  EXPECT_EQ(s.max_subscribers, 32u);
  EXPECT_EQ(s.destination_streams, StreamSet::all());
}

TEST(PublishSettings, ErrorsNameThePointer) {
  config::PublishOptions o;
  o.control = "nowhere";
  try {
    PublishSettings::from_options(o);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/publish/control: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace rimu::publish
