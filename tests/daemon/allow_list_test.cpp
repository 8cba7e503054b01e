// The CIDR allow-list: prefixes of both families, bare addresses, IPv4-mapped sources,
// bad entries named by their index.
#include <gtest/gtest.h>

#include "daemon/publish/allow_list.hpp"

namespace rimu::publish {
namespace {

using boost::asio::ip::make_address;

TEST(AllowList, DefaultLoopback) {
  const AllowList a = *AllowList::parse({"127.0.0.0/8", "::1/128"});
  EXPECT_TRUE(a.allows(make_address("127.0.0.1")));
  EXPECT_TRUE(a.allows(make_address("127.255.1.2")));
  EXPECT_TRUE(a.allows(make_address("::1")));
  EXPECT_TRUE(a.allows(make_address("::ffff:127.0.0.1")));  // a dual-stack socket's view of IPv4
  EXPECT_FALSE(a.allows(make_address("128.0.0.1")));
  EXPECT_FALSE(a.allows(make_address("10.0.0.1")));
  EXPECT_FALSE(a.allows(make_address("::2")));
  EXPECT_FALSE(a.allows(make_address("fe80::1")));
}

TEST(AllowList, PrefixLengths) {
  const AllowList a = *AllowList::parse({"192.168.1.0/24", "10.1.2.3", "fd00::/8", "172.16.0.0/12"});
  EXPECT_TRUE(a.allows(make_address("192.168.1.255")));
  EXPECT_FALSE(a.allows(make_address("192.168.2.0")));
  EXPECT_TRUE(a.allows(make_address("10.1.2.3")));
  EXPECT_FALSE(a.allows(make_address("10.1.2.4")));
  EXPECT_TRUE(a.allows(make_address("fdab::1")));
  EXPECT_FALSE(a.allows(make_address("fe00::1")));
  EXPECT_TRUE(a.allows(make_address("172.31.255.255")));
  EXPECT_FALSE(a.allows(make_address("172.32.0.0")));
}

TEST(AllowList, EverythingAndNothing) {
  const AllowList all = *AllowList::parse({"0.0.0.0/0", "::/0"});
  EXPECT_TRUE(all.allows(make_address("8.8.8.8")));
  EXPECT_TRUE(all.allows(make_address("2001:db8::1")));
  const AllowList none = *AllowList::parse({});
  EXPECT_FALSE(none.allows(make_address("127.0.0.1")));
}

TEST(AllowList, HostBitsAreIgnored) {
  const Expected<net::Cidr> c = net::Cidr::read("192.168.1.77/24");
  ASSERT_TRUE(c) << c.error().text();
  EXPECT_EQ(c->to_string(), "192.168.1.0/24");
  EXPECT_TRUE(c->contains(make_address("192.168.1.1")));
  EXPECT_EQ(net::Cidr::read("2001:db8::ff/120")->to_string(), "2001:db8::/120");
}

TEST(AllowList, BadEntriesNameTheirIndex) {
  for (const char* bad : {"localhost", "127.0.0.1/33", "::1/129", "10.0.0.0/", "10.0.0.0/x", "", "1.2.3.4/8/8"}) {
    const Expected<AllowList> r = AllowList::parse({"127.0.0.0/8", bad});
    ASSERT_FALSE(r) << "accepted " << bad;
    EXPECT_EQ(r.error().kind, ErrorKind::invalid);
    EXPECT_EQ(r.error().pointer, "/publish/allow/1");
    EXPECT_EQ(r.error().text().rfind("/publish/allow/1: ", 0), 0u) << r.error().text();
  }
}

}  // namespace
}  // namespace rimu::publish
