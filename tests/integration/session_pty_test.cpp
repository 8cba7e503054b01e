// The device session end to end: DeviceSession, through the project's serial transport
// opening rimu-sim's pseudo-terminal, configures the simulated MTi-1 — identity read, output
// changed, measurement resumed — and the stream that follows carries what was configured.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/session/device_session.hpp"
#include "drivers/transport/serial_transport.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "tests/support/background_process.hpp"
#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

using namespace std::chrono_literals;

/// rimu-sim on a pty link, stopped with SIGTERM at the end.
struct PtySim {
  TempDir dir;
  std::string link = dir.file("mti");
  std::unique_ptr<BackgroundProcess> process;

  explicit PtySim(std::vector<std::string> args) {
    args.insert(args.end(), {"--set", "duration_s=3600", "--pty", link});
    process = std::make_unique<BackgroundProcess>(bin("rimu-sim"), args, dir.file("sim.log"));
    wait_until([&] { return std::filesystem::exists(link) || !process->running(); }, 10s);
    wait_until([&] { return process->log().find("measurement state") != std::string::npos || !process->running(); },
               10s);
  }
  ~PtySim() {
    process->signal(SIGTERM);
    process->wait(5s);
  }
};

/// How long a session or the samples after it may take on a loaded machine with ASan
/// builds: a bound against hanging, not an expectation of speed.
constexpr auto session_patience = 20s;

/// One open of the line, one session on it, then (when it measures) the stream until
/// `want_samples` MTData2 samples arrived (or `session_patience` passed).
struct SessionRun {
  std::optional<session::SessionResult> result;
  std::vector<xbus::Mtdata2Sample> samples;
  std::vector<std::vector<std::uint16_t>> items;
  std::string open_error;
};

SessionRun configure(const std::string& path, unsigned baud, const session::SessionOptions& options,
                     std::size_t want_samples = 50) {
  SessionRun run;
  boost::asio::io_context io;
  transport::SerialOptions serial;
  serial.path = path;
  serial.baud = baud;
  auto opened = transport::open_serial(io, serial);
  if (!opened) {
    run.open_error = opened.error().message;
    return run;
  }
  std::unique_ptr<transport::SerialTransport> link = std::move(*opened);
  xbus::FrameParser parser;
  auto take = [&](std::span<const std::uint8_t> bytes) {
    parser.feed(bytes, [&](const xbus::Frame& f) {
      if (f.mid != xbus::mid::mtdata2) return;
      xbus::Mtdata2Sample s;
      if (!xbus::decode_mtdata2(f.payload, s)) return;
      run.samples.push_back(s);
      std::vector<std::uint16_t> xdis;
      xbus::walk_mtdata2(f.payload, [&](const xbus::Mtdata2Item& item) { xdis.push_back(item.xdi); });
      run.items.push_back(std::move(xdis));
    });
  };
  std::array<std::byte, 4096> buf{};
  std::function<void()> read = [&] {
    link->async_read_some(buf, [&](const boost::system::error_code& ec, std::size_t n) {
      if (ec) return;
      take(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(buf.data()), n));
      read();
    });
  };
  session::DeviceSession session(io, *link, options);
  session.start([&](const session::SessionResult& r, std::span<const std::byte> rest) {
    run.result = r;
    if (r.outcome != session::Outcome::measuring && r.outcome != session::Outcome::passive) return;
    take(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size()));
    read();  // the daemon's read loop starts here
  });
  const auto deadline = std::chrono::steady_clock::now() + session_patience;
  while (!run.result && std::chrono::steady_clock::now() < deadline) io.run_for(10ms);
  if (run.result && (run.result->outcome == session::Outcome::measuring ||
                     run.result->outcome == session::Outcome::passive)) {
    const auto end = std::chrono::steady_clock::now() + session_patience;
    while (run.samples.size() < want_samples && std::chrono::steady_clock::now() < end) io.run_for(10ms);
  }
  link->close();
  io.run_for(10ms);
  return run;
}

std::string failure_text(const SessionRun& run) {
  if (!run.open_error.empty()) return run.open_error;
  if (!run.result) return "no result";
  return run.result->error ? run.result->error->message : session::to_string(run.result->outcome);
}

session::SessionOptions options_for(double rate_hz, bool high_rate, double high_rate_hz) {
  session::SessionOptions o;
  o.output = session::output_settings(rate_hz, high_rate, high_rate_hz);
  o.step_timeout = 1000ms;
  o.step_tries = 3;
  return o;
}

TEST(SessionPty, ConfiguresTheSimulatedDeviceEndToEnd) {
  PtySim sim({});
  ASSERT_TRUE(std::filesystem::exists(sim.link)) << sim.process->log();
  const session::SessionOptions o = options_for(50.0, false, 1000.0);
  const SessionRun run = configure(sim.link, 115200, o);
  ASSERT_TRUE(run.result) << failure_text(run);
  ASSERT_EQ(run.result->outcome, session::Outcome::measuring) << failure_text(run) << "\n" << sim.process->log();
  const session::DeviceInfo& d = run.result->device;
  EXPECT_EQ(d.device_id >> 20, 0x0E3u);
  EXPECT_EQ(d.product_code.rfind("MTi-1-", 0), 0u) << d.product_code;
  EXPECT_FALSE(d.firmware_text().empty());
  EXPECT_EQ(d.output, o.output);

  // The stream now carries the configured items at 50 Hz.
  ASSERT_GE(run.samples.size(), 20u) << sim.process->log();
  const std::vector<std::uint16_t> items{0x1020, 0x1060, 0x4020, 0x8020, 0xE020};
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    EXPECT_EQ(run.items[i], items) << "frame " << i;
    if (i > 0) {
      EXPECT_EQ(*run.samples[i].sample_time_fine - *run.samples[i - 1].sample_time_fine, 200u) << "frame " << i;
    }
  }
  EXPECT_NE(sim.process->log().find("GoToMeasurement: measurement state"), std::string::npos);
}

TEST(SessionPty, HighRateNeedsTheBaudChangeAndThenMeasures) {
  PtySim sim({"--set", "sensor.rate_hz=1000"});
  ASSERT_TRUE(std::filesystem::exists(sim.link)) << sim.process->log();
  // Without set_baud the emulated device refuses: 1000 Hz does not fit 115200 baud.
  session::SessionOptions o = options_for(100.0, true, 1000.0);
  const SessionRun refused = configure(sim.link, 115200, o);
  ASSERT_TRUE(refused.result) << failure_text(refused);
  ASSERT_EQ(refused.result->outcome, session::Outcome::failed);
  EXPECT_EQ(refused.result->error->step, session::SessionStep::go_to_measurement);
  EXPECT_EQ(refused.result->error->device_error, 41);
  EXPECT_NE(refused.result->error->message.find("set_baud"), std::string::npos) << refused.result->error->message;

  // With set_baud: the first session switches the baud and asks for a reopen …
  o.set_baud = 921600;
  o.line_baud = 115200;
  const SessionRun switched = configure(sim.link, 115200, o);
  ASSERT_TRUE(switched.result) << failure_text(switched);
  ASSERT_EQ(switched.result->outcome, session::Outcome::reopen_needed) << failure_text(switched);
  ASSERT_EQ(switched.result->reopen_baud, 921600u);
  // … the second, at the new rate, goes to measurement.
  o.line_baud = switched.result->reopen_baud;
  const SessionRun run = configure(sim.link, switched.result->reopen_baud, o, 200);
  ASSERT_TRUE(run.result) << failure_text(run);
  ASSERT_EQ(run.result->outcome, session::Outcome::measuring) << failure_text(run) << "\n" << sim.process->log();
  ASSERT_GE(run.samples.size(), 100u);
  const std::vector<std::uint16_t> items{0x1020, 0x1060, 0x4040, 0x8040, 0xE020};
  for (std::size_t i = 1; i < run.samples.size(); ++i) {
    EXPECT_EQ(run.items[i], items);
    EXPECT_TRUE(run.samples[i].acceleration_hr);
    EXPECT_TRUE(run.samples[i].rate_of_turn_hr);
    EXPECT_EQ(*run.samples[i].sample_time_fine - *run.samples[i - 1].sample_time_fine, 10u) << "frame " << i;
  }
}

TEST(SessionPty, PassiveSessionLeavesTheDeviceAlone) {
  PtySim sim({});
  session::SessionOptions o = options_for(50.0, false, 1000.0);
  o.configure = false;
  const SessionRun run = configure(sim.link, 115200, o, 20);
  ASSERT_TRUE(run.result) << failure_text(run);
  EXPECT_EQ(run.result->outcome, session::Outcome::passive);
  ASSERT_GE(run.samples.size(), 10u);
  EXPECT_EQ(*run.samples[1].sample_time_fine - *run.samples[0].sample_time_fine, 100u);  // the default 100 Hz
  EXPECT_EQ(sim.process->log().find("GoToConfig"), std::string::npos);
}

}  // namespace
}  // namespace rimu::test
