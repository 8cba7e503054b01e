// The control socket's work per wake-up, on a real UDP socket: a burst waiting in the kernel
// is read control_batch datagrams at a time, at most control_batches_per_wake reads in a
// row, then the socket rests control_pace — and every datagram is still answered.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <array>
#include <chrono>
#include <string>

#include "daemon/publish/publisher.hpp"
#include "daemon/reply_format_json.hpp"

namespace rimu::publish {
namespace {

namespace asio = boost::asio;
using asio::ip::udp;

TEST(Publisher, ABurstIsReadInBoundedBatchesAndAllOfItAnswered) {
  asio::io_context io;
  PublishSettings s;
  s.control = udp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
  s.allow = *AllowList::parse({"127.0.0.0/8"});
  s.host_request_rate_per_s = 1000;  // the burst is within one host's budget
  JsonReplyFormat format{[] { return std::string("{}"); }};
  Publisher publisher(io, s, format);

  udp::socket client(io, udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  // version, padded with spaces so that its reply fits 4× the request
  const std::string request = R"({"cmd":"version"})" + std::string(60, ' ');
  constexpr unsigned burst = 100;  // queued before the publisher reads anything
  for (unsigned i = 0; i < burst; ++i) client.send_to(asio::buffer(request), publisher.local_endpoint());

  publisher.start();
  // Until every datagram is answered (a deadline, not a duration: two 1 ms pauses come first).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (publisher.send_counters().sent < burst && std::chrono::steady_clock::now() < deadline)
    io.run_one_for(std::chrono::milliseconds(100));

  // 100 = 16 + 16 + 16 + 16 | pause | 16 + 16 + 4 | pause | nothing: wait for readiness
  const unsigned reads = (burst + control_batch - 1) / control_batch;
  const unsigned wakes = (reads + control_batches_per_wake - 1) / control_batches_per_wake;
  const SendCounters& c = publisher.send_counters();
  EXPECT_EQ(c.control_batches, reads);
  EXPECT_EQ(c.control_yields, reads - wakes);
  EXPECT_EQ(c.sent, burst);
  EXPECT_EQ(publisher.control_counters().requests, burst);

  unsigned replies = 0;
  client.non_blocking(true);
  std::array<char, 512> buf{};
  boost::system::error_code ec;
  while (client.receive(asio::buffer(buf), 0, ec) > 0 && !ec) ++replies;
  EXPECT_EQ(replies, burst);
  publisher.stop();
}

}  // namespace
}  // namespace rimu::publish
