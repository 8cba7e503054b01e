// DeviceSession (the Asio adapter) over a real socketpair and over a pseudo-terminal opened
// by the project's serial transport, against a scripted device on the other end.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/session/device_session.hpp"
#include "drivers/transport/serial_transport.hpp"
#include "drivers/transport/stream_transport.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "tests/drivers/session/fake_mti.hpp"

namespace rimu::session {
namespace {

using namespace std::chrono_literals;
using FdTransport = transport::StreamTransport<boost::asio::posix::stream_descriptor>;

/// Runs `io` until `done()` or a hang-catching timeout.
bool run_until(boost::asio::io_context& io, const std::function<bool()>& done, std::chrono::milliseconds limit = 10s) {
  io.restart();
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < deadline) io.run_for(5ms);
  return done();
}

SessionOptions fast_options() {
  SessionOptions o;
  o.output = output_settings(50.0, false, 1000.0);
  o.step_timeout = 300ms;
  o.step_tries = 3;
  return o;
}

/// A socketpair: the session's transport on one end, the fake device on the other.
struct SocketPairRig {
  boost::asio::io_context io;
  std::unique_ptr<FdTransport> link;
  std::unique_ptr<test::FakeMti> device;

  explicit SocketPairRig(test::FakeScript script = {}) {
    ::signal(SIGPIPE, SIG_IGN);  // the fake device may write after the session closed its end
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) throw std::runtime_error("socketpair");
    link = std::make_unique<FdTransport>(boost::asio::posix::stream_descriptor(io, fds[0]), "socketpair");
    device = std::make_unique<test::FakeMti>(io, fds[1], script);
    device->start();
  }
};

struct Ended {
  std::optional<SessionResult> result;
  std::vector<std::uint8_t> rest;
  int calls = 0;

  DeviceSession::DoneHandler handler() {
    return [this](const SessionResult& r, std::span<const std::byte> bytes) {
      result = r;
      const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data());
      rest.assign(p, p + bytes.size());
      ++calls;
    };
  }
};

/// Every frame in `bytes` is a complete MTData2 frame (or `bytes` ends inside one).
bool only_mtdata2(const std::vector<std::uint8_t>& bytes) {
  xbus::FrameParser parser;
  bool ok = true;
  parser.feed(bytes, [&](const xbus::Frame& f) { ok = ok && f.mid == xbus::mtdata2_mid; });
  return ok && parser.counters().bytes_skipped == 0;
}

TEST(DeviceSession, ConfiguresAStreamingDeviceOverASocketpair) {
  SocketPairRig rig;
  const SessionOptions o = fast_options();
  DeviceSession session(rig.io, *rig.link, o);
  Ended ended;
  session.start(ended.handler());
  EXPECT_TRUE(session.running());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  EXPECT_EQ(ended.calls, 1);
  ASSERT_TRUE(ended.result);
  ASSERT_EQ(ended.result->outcome, Outcome::measuring) << (ended.result->error ? ended.result->error->message : "");
  EXPECT_EQ(ended.result->device.product_code, "MTi-1-8A7G6");
  EXPECT_EQ(ended.result->device.device_id, 0x0E300123u);
  EXPECT_EQ(ended.result->device.output, o.output);
  EXPECT_GE(ended.result->mtdata2_skipped, 1u);  // the burst queued ahead of the ack
  EXPECT_FALSE(session.running());
  EXPECT_TRUE(rig.device->measuring());
  EXPECT_EQ(rig.device->output(), o.output);
  const std::vector<std::uint8_t> expected{0x30, 0x00, 0x1C, 0x12, 0xC0, 0x10};
  EXPECT_EQ(rig.device->requests(), expected);
  EXPECT_TRUE(only_mtdata2(ended.rest));
  EXPECT_TRUE(rig.link->is_open());
  // No read of the session is left pending: the owner can read the stream now.
  std::array<std::byte, 512> buf{};
  std::size_t got = 0;
  rig.link->async_read_some(buf, [&](const boost::system::error_code& ec, std::size_t n) { got = ec ? 0 : n; });
  ASSERT_TRUE(run_until(rig.io, [&] { return got > 0; }));
}

TEST(DeviceSession, IncrementsConfigureTheDeviceForDeltaQAndDeltaV) {
  SocketPairRig rig;
  SessionOptions o = fast_options();
  o.output = output_settings(100.0, false, 1000.0, xbus::InertialInput::increments);
  DeviceSession session(rig.io, *rig.link, o);
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::measuring) << (ended.result->error ? ended.result->error->message : "");
  const std::vector<xbus::OutputSetting> asked{{xbus::xdi::packet_counter, xbus::every_packet},
                                               {xbus::xdi::sample_time_fine, xbus::every_packet},
                                               {xbus::xdi::delta_v, 100},
                                               {xbus::xdi::delta_q, 100},
                                               {xbus::xdi::status_word, xbus::every_packet}};
  EXPECT_EQ(rig.device->output(), asked);  // what the device was set to
  EXPECT_EQ(ended.result->device.output, asked);  // and echoed
}

TEST(DeviceSession, FedByTheOwnerEndsInsideFeed) {
  SocketPairRig rig;
  DeviceSession session(rig.io, *rig.link, fast_options());
  Ended ended;
  session.start(ended.handler(), DeviceSession::Reads::fed);
  std::array<std::byte, 256> buf{};
  std::vector<std::uint8_t> after;  // what the owner gets after the session ended
  std::function<void()> read = [&] {
    rig.link->async_read_some(buf, [&](const boost::system::error_code& ec, std::size_t n) {
      if (ec) return;
      if (ended.calls == 0) {
        session.feed(std::span<const std::byte>(buf.data(), n));
      } else {
        const auto* p = reinterpret_cast<const std::uint8_t*>(buf.data());
        after.insert(after.end(), p, p + n);
      }
      read();
    });
  };
  read();
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0 && after.size() > 200; }));
  ASSERT_EQ(ended.result->outcome, Outcome::measuring);
  std::vector<std::uint8_t> stream = ended.rest;
  stream.insert(stream.end(), after.begin(), after.end());
  EXPECT_TRUE(only_mtdata2(stream));
}

TEST(DeviceSession, LostAckIsRetried) {
  test::FakeScript script;
  script.ignore_go_to_config = 1;
  SocketPairRig rig(script);
  DeviceSession session(rig.io, *rig.link, fast_options());
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::measuring);
  EXPECT_EQ(std::count(rig.device->requests().begin(), rig.device->requests().end(), 0x30), 2);
}

TEST(DeviceSession, ADeviceInItsPowerOnWindowIsConfiguredWithoutWaitingTheStepTimeout) {
  // The device hears nothing for 0.3 s after the link comes up; with a step_timeout of a
  // minute only the quick resends on the silent line can reach it within the test's limit.
  test::FakeScript script;
  script.deaf_for = 300ms;
  SocketPairRig rig(script);
  SessionOptions o = fast_options();
  o.step_timeout = 60s;
  o.step_tries = 1;
  DeviceSession session(rig.io, *rig.link, o);
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::measuring) << (ended.result->error ? ended.result->error->message : "");
  EXPECT_GE(std::count(rig.device->requests().begin(), rig.device->requests().end(), 0x30), 2);
  EXPECT_TRUE(rig.device->measuring());
}

TEST(DeviceSession, SilentDeviceTimesOutAndTheLinkIsClosed) {
  test::FakeScript script;
  script.silent = true;
  SocketPairRig rig(script);
  SessionOptions o = fast_options();
  o.step_timeout = 100ms;
  o.step_tries = 2;
  DeviceSession session(rig.io, *rig.link, o);
  Ended ended;
  const auto began = std::chrono::steady_clock::now();
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  const auto took = std::chrono::steady_clock::now() - began;
  // Not before its 2 tries of 0.1 s (timers never fire early); how much later depends on
  // the machine's load, so the upper bound is the try count and the message below.
  EXPECT_GE(took, 200ms);
  ASSERT_EQ(ended.result->outcome, Outcome::failed);
  EXPECT_EQ(ended.result->error->kind, FailureKind::timeout);
  EXPECT_EQ(ended.result->error->message.rfind("GoToConfig: no ack after 2 tries of 0.1 s although", 0), 0u)
      << ended.result->error->message;
  EXPECT_FALSE(rig.link->is_open());
  EXPECT_EQ(std::count(rig.device->requests().begin(), rig.device->requests().end(), 0x30), 2);
}

TEST(DeviceSession, LinkClosedByTheDeviceIsALinkFailure) {
  test::FakeScript script;
  script.close_on_go_to_config = true;
  SocketPairRig rig(script);
  DeviceSession session(rig.io, *rig.link, fast_options());
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::failed);
  EXPECT_EQ(ended.result->error->kind, FailureKind::link);
  EXPECT_EQ(ended.result->error->message, "GoToConfig: the link closed (socketpair)");
}

TEST(DeviceSession, Error41ReplyIsReported) {
  test::FakeScript script;
  script.error_on_go_to_measurement = 41;
  SocketPairRig rig(script);
  DeviceSession session(rig.io, *rig.link, fast_options());
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::failed);
  EXPECT_EQ(ended.result->error->device_error, 41);
  EXPECT_NE(ended.result->error->message.find("baud rate is too low"), std::string::npos);
}

TEST(DeviceSession, PassiveSessionReportsOnTheIoContextAndSendsNothing) {
  SocketPairRig rig;
  SessionOptions o = fast_options();
  o.configure = false;
  DeviceSession session(rig.io, *rig.link, o);
  Ended ended;
  session.start(ended.handler());
  EXPECT_EQ(ended.calls, 0);  // never inside start()
  ASSERT_TRUE(run_until(rig.io, [&] { return ended.calls > 0; }));
  EXPECT_EQ(ended.result->outcome, Outcome::passive);
  run_until(rig.io, [] { return false; }, 50ms);
  EXPECT_TRUE(rig.device->requests().empty());
}

TEST(DeviceSession, CancelledSessionNeverCallsItsHandler) {
  test::FakeScript script;
  script.silent = true;
  SocketPairRig rig(script);
  Ended ended;
  {
    DeviceSession session(rig.io, *rig.link, fast_options());
    session.start(ended.handler());
    run_until(rig.io, [] { return false; }, 50ms);
  }
  run_until(rig.io, [] { return false; }, 1200ms);
  EXPECT_EQ(ended.calls, 0);
}

TEST(DeviceSession, HandlerMayDestroyTheSession) {
  SocketPairRig rig;
  auto session = std::make_unique<DeviceSession>(rig.io, *rig.link, fast_options());
  int calls = 0;
  session->start([&](const SessionResult&, std::span<const std::byte>) {
    ++calls;
    session.reset();
  });
  ASSERT_TRUE(run_until(rig.io, [&] { return calls > 0; }));
  run_until(rig.io, [] { return false; }, 50ms);
  EXPECT_EQ(calls, 1);
}

TEST(DeviceSession, ConfiguresThroughTheSerialTransportOnAPseudoTerminal) {
  boost::asio::io_context io;
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  char name[128];
  ASSERT_EQ(::ptsname_r(master, name, sizeof name), 0);

  transport::SerialOptions serial;
  serial.path = name;
  auto opened = transport::open_serial(io, serial);
  ASSERT_TRUE(opened) << opened.error().text();
  std::unique_ptr<transport::SerialTransport> link = std::move(*opened);
  test::FakeMti device(io, master, {});
  device.start();

  SessionOptions o = fast_options();
  o.output = output_settings(100.0, true, 400.0);
  DeviceSession session(io, *link, o);
  Ended ended;
  session.start(ended.handler());
  ASSERT_TRUE(run_until(io, [&] { return ended.calls > 0; }));
  ASSERT_EQ(ended.result->outcome, Outcome::measuring) << (ended.result->error ? ended.result->error->message : "");
  EXPECT_EQ(device.output(), o.output);
  EXPECT_TRUE(only_mtdata2(ended.rest));
  device.close();
}

}  // namespace
}  // namespace rimu::session
