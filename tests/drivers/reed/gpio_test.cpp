// The GPIO reed source: the request builder (pure), the event decoder and its seqno-gap
// logic fed real gpio_v2_line_event bytes through a pipe or a socketpair standing in for
// the kernel's request fd, and the error for a missing chip.
#include "drivers/reed/gpio_event_decoder.hpp"
#include "drivers/reed/gpio_line_request.hpp"
#include "drivers/reed/gpio_reed_source.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace rimu::reed {
namespace {

gpio_v2_line_event make_event(std::uint64_t ts, bool rising, std::uint32_t line, std::uint32_t seqno,
                              std::uint32_t line_seqno) {
  gpio_v2_line_event e;
  std::memset(&e, 0, sizeof e);
  e.timestamp_ns = ts;
  e.id = rising ? GPIO_V2_LINE_EVENT_RISING_EDGE : GPIO_V2_LINE_EVENT_FALLING_EDGE;
  e.offset = line;
  e.seqno = seqno;
  e.line_seqno = line_seqno;
  return e;
}

void write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    ASSERT_GT(w, 0);
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

TEST(GpioLineRequest, BuildsInputBothEdgesWithDebounceAttribute) {
  GpioOptions o;
  o.line = 17;
  o.debounce_us = 500;
  o.event_buffer_size = 32;
  const gpio_v2_line_request r = build_line_request(o);
  EXPECT_EQ(r.num_lines, 1u);
  EXPECT_EQ(r.offsets[0], 17u);
  EXPECT_STREQ(r.consumer, "rimud");
  EXPECT_EQ(r.event_buffer_size, 32u);
  EXPECT_EQ(r.config.flags,
            GPIO_V2_LINE_FLAG_INPUT | GPIO_V2_LINE_FLAG_EDGE_RISING | GPIO_V2_LINE_FLAG_EDGE_FALLING);
  ASSERT_EQ(r.config.num_attrs, 1u);
  EXPECT_EQ(r.config.attrs[0].attr.id, static_cast<__u32>(GPIO_V2_LINE_ATTR_ID_DEBOUNCE));
  EXPECT_EQ(r.config.attrs[0].attr.debounce_period_us, 500u);
  EXPECT_EQ(r.config.attrs[0].mask, 1u);
  EXPECT_EQ(r.fd, 0);
  for (auto pad : r.padding) EXPECT_EQ(pad, 0u);
  for (auto pad : r.config.padding) EXPECT_EQ(pad, 0u);
}

TEST(GpioLineRequest, ActiveLowBiasAndRealtimeClockFlags) {
  GpioOptions o;
  o.active_low = true;
  o.bias = GpioBias::pull_up;
  o.event_clock = GpioEventClock::realtime;
  const gpio_v2_line_request r = build_line_request(o);
  EXPECT_NE(r.config.flags & GPIO_V2_LINE_FLAG_ACTIVE_LOW, 0u);
  EXPECT_NE(r.config.flags & GPIO_V2_LINE_FLAG_BIAS_PULL_UP, 0u);
  EXPECT_NE(r.config.flags & GPIO_V2_LINE_FLAG_EVENT_CLOCK_REALTIME, 0u);
  EXPECT_EQ(r.config.flags & (GPIO_V2_LINE_FLAG_OUTPUT | GPIO_V2_LINE_FLAG_BIAS_PULL_DOWN), 0u);
  EXPECT_EQ(r.config.num_attrs, 0u);  // no debounce asked for
  EXPECT_EQ(parse_gpio_bias("pull-down"), GpioBias::pull_down);
  EXPECT_FALSE(parse_gpio_bias("up").has_value());
}

TEST(GpioLineRequest, ChipPath) {
  GpioOptions o;
  o.chip = "gpiochip2";
  EXPECT_EQ(chip_path(o), "/dev/gpiochip2");
}

TEST(GpioLineRequest, MissingChipGivesAClearError) {
  GpioOptions o;
  o.chip = "/dev/gpiochip97";
  try {
    GpioLineRequest request(o);
    FAIL() << "opened a chip that does not exist";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    EXPECT_EQ(std::string(e.what()).rfind("cannot open GPIO chip /dev/gpiochip97 \u2014 is this the right chip", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(GpioReedSource(o, ReedCallbacks{}), std::system_error);
}

TEST(GpioLineRequest, ANonGpioDeviceIsRefusedByTheIoctl) {
  GpioOptions o;
  o.chip = "/dev/null";
  try {
    GpioLineRequest request(o);
    FAIL() << "/dev/null took a GPIO line request";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot request line 0 of /dev/null"), std::string::npos) << e.what();
  }
}

TEST(GpioEventDecoder, DecodesRecordsFromAPipeInArbitraryPieces) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::vector<gpio_v2_line_event> events{
      make_event(1'000'000'000, true, 4, 1, 1),   // closes
      make_event(1'020'000'000, false, 4, 2, 2),  // opens
      make_event(1'100'000'000, true, 4, 5, 5),   // line_seqno 3 and 4 dropped by the kernel
      make_event(1'120'000'000, false, 4, 6, 6),
  };
  write_all(fds[1], events.data(), events.size() * sizeof(gpio_v2_line_event));
  ::close(fds[1]);
  GpioEventDecoder decoder(4, -500'000);  // 500 µs debounce compensation
  std::vector<HostEdge> edges;
  std::vector<std::byte> chunk(29);  // deliberately not a multiple of 48
  for (;;) {
    const ssize_t n = ::read(fds[0], chunk.data(), chunk.size());
    ASSERT_GE(n, 0);
    if (n == 0) break;
    decoder.feed(std::span<const std::byte>(chunk.data(), static_cast<std::size_t>(n)),
                 [&](const HostEdge& e) { edges.push_back(e); });
  }
  ::close(fds[0]);
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_EQ(edges[0].host_ns, 999'500'000);
  EXPECT_TRUE(edges[0].closed);
  EXPECT_EQ(edges[0].lost_before, 0u);
  EXPECT_FALSE(edges[1].closed);
  EXPECT_EQ(edges[1].lost_before, 0u);
  EXPECT_TRUE(edges[2].closed);
  EXPECT_EQ(edges[2].lost_before, 2u);
  EXPECT_EQ(edges[3].lost_before, 0u);
  EXPECT_EQ(decoder.stats().events, 4u);
  EXPECT_EQ(decoder.stats().lost, 2u);
}

TEST(GpioEventDecoder, CountsEventsLostBeforeTheFirstReadAndAcrossTheWrap) {
  GpioEventDecoder decoder(0);
  std::vector<HostEdge> edges;
  const auto feed = [&](const gpio_v2_line_event& e) {
    decoder.feed(std::as_bytes(std::span(&e, 1)), [&](const HostEdge& h) { edges.push_back(h); });
  };
  feed(make_event(10, true, 0, 3, 3));  // 1 and 2 overflowed before we read
  feed(make_event(20, false, 0, 0xFFFFFFFF, 0xFFFFFFFF));
  feed(make_event(30, true, 0, 0, 0));  // wrapped: 0xFFFFFFFF + 1
  feed(make_event(40, false, 0, 2, 2));  // 1 lost across the wrap
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_EQ(edges[0].lost_before, 2u);
  EXPECT_EQ(edges[2].lost_before, 0u);
  EXPECT_EQ(edges[3].lost_before, 1u);
}

TEST(GpioEventDecoder, SkipsOtherLinesAndUnknownIds) {
  GpioEventDecoder decoder(4);
  int edges = 0;
  gpio_v2_line_event other = make_event(1, true, 5, 1, 1);
  gpio_v2_line_event bad = make_event(2, true, 4, 2, 1);
  bad.id = 7;
  decoder.feed(std::as_bytes(std::span(&other, 1)), [&](const HostEdge&) { ++edges; });
  decoder.feed(std::as_bytes(std::span(&bad, 1)), [&](const HostEdge&) { ++edges; });
  EXPECT_EQ(edges, 0);
  EXPECT_EQ(decoder.stats().other_line, 1u);
  EXPECT_EQ(decoder.stats().malformed, 1u);
}

TEST(GpioReedSource, ReadsRecordsOnItsThreadFromAFakeRequestFd) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv), 0);
  std::mutex m;
  std::condition_variable cv;
  std::vector<HostEdge> edges;
  ReedCallbacks cb;
  cb.on_edge = [&](const HostEdge& e) {
    std::lock_guard lock(m);
    edges.push_back(e);
    cv.notify_all();
  };
  GpioReedSource source(sv[0], 3, 0, cb);  // takes sv[0]
  // The kernel hands out whole records per read, possibly several: one then two.
  const gpio_v2_line_event a = make_event(5'000, true, 3, 1, 1);
  const gpio_v2_line_event bc[2] = {make_event(6'000, false, 3, 2, 2), make_event(9'000, true, 3, 4, 4)};
  write_all(sv[1], &a, sizeof a);
  write_all(sv[1], bc, sizeof bc);
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return edges.size() == 3; }));
  }
  source.stop();
  ::close(sv[1]);
  EXPECT_EQ(edges[0].host_ns, 5'000);
  EXPECT_TRUE(edges[0].closed);
  EXPECT_FALSE(edges[1].closed);
  EXPECT_EQ(edges[2].lost_before, 1u);
  EXPECT_EQ(source.stats().lost, 1u);
}

TEST(GpioReedSource, ReportsTheFdClosingAndStopsCleanly) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::mutex m;
  std::condition_variable cv;
  std::string error;
  ReedCallbacks cb;
  cb.on_error = [&](const std::string& e) {
    std::lock_guard lock(m);
    error = e;
    cv.notify_all();
  };
  GpioReedSource source(fds[0], 0, 0, cb);
  ::close(fds[1]);  // the writer goes away: end of file
  std::unique_lock lock(m);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return !error.empty(); }));
  EXPECT_NE(error.find("closed"), std::string::npos) << error;
}

}  // namespace
}  // namespace rimu::reed
