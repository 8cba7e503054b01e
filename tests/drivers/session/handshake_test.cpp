// The handshake state machine against scripted device replies (no I/O).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "drivers/session/handshake.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/frame_writer.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "tests/drivers/session/session_test_support.hpp"

namespace rimu::session {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

const SessionClock::time_point t0{std::chrono::seconds(1000)};

SessionOptions default_options() {
  SessionOptions o;
  o.output = output_settings(100.0, false, 1000.0);
  return o;
}

/// Feeds every frame of `bytes` (parsed) to the handshake; returns everything it sent.
struct Driver {
  explicit Driver(Handshake& handshake) : hs(handshake) {}
  Handshake& hs;
  xbus::FrameParser parser;
  Bytes sent;
  bool finished = false;

  void take(const HandshakeOutput& out) {
    sent.insert(sent.end(), out.send.begin(), out.send.end());
    finished = finished || out.finished;
  }
  void device(const Bytes& bytes, SessionClock::time_point now = t0) {
    parser.feed(bytes, [&](const xbus::Frame& f) { take(hs.on_frame(f, now)); });
  }
  void tick(SessionClock::time_point now) { take(hs.on_tick(now)); }
  Bytes take_sent() { return std::exchange(sent, {}); }
};

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// Runs the identity steps with good replies (after the GoToConfig ack).
void answer_identity(Driver& d) {
  EXPECT_EQ(d.take_sent(), xbus::make_req_did());
  d.device(xbus::make_device_id(0x0E300123));
  EXPECT_EQ(d.take_sent(), xbus::make_req_product_code());
  d.device(xbus::make_product_code("MTi-1-8A7G6"));
  EXPECT_EQ(d.take_sent(), xbus::make_req_fw_rev());
  d.device(xbus::make_firmware_revision({1, 2, 3, std::nullopt, std::nullopt}));
}

/// Runs the identity and output steps with good replies (after the GoToConfig ack).
void answer_identity_and_output(Driver& d, const SessionOptions& o) {
  answer_identity(d);
  EXPECT_EQ(d.take_sent(), xbus::make_set_output_configuration(o.output));
  d.device(xbus::make_output_configuration(o.output));
}

TEST(Handshake, AckBuriedBehindMtdata2FramesThenFullConfiguration) {
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  ASSERT_EQ(hs.step(), SessionStep::go_to_config);

  // A streaming device: 200 MTData2 frames, a bridge frame, a corrupt frame, then the ack
  // and more MTData2 frames already queued behind it — all in one chunk.
  Bytes line;
  for (int i = 0; i < 200; ++i) test::append_mtdata2(line, static_cast<std::uint16_t>(i));
  const std::uint8_t edge[7] = {0, 1, 1, 0, 0, 0, 5};
  const Bytes bridge = xbus::make_frame(0xF1, edge);
  line.insert(line.end(), bridge.begin(), bridge.end());
  Bytes corrupt = xbus::make_ack(xbus::mid::go_to_config);
  corrupt.back() ^= 0x55;  // a damaged ack must not count
  line.insert(line.end(), corrupt.begin(), corrupt.end());
  test::append_mtdata2(line, 200);
  d.device(line);
  EXPECT_TRUE(d.take_sent().empty());
  EXPECT_EQ(hs.step(), SessionStep::go_to_config);

  Bytes tail = xbus::make_ack(xbus::mid::go_to_config);
  test::append_mtdata2(tail, 201);
  d.device(tail);
  answer_identity_and_output(d, o);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_measurement());
  EXPECT_FALSE(d.finished);
  d.device(xbus::make_ack(xbus::mid::go_to_measurement));
  ASSERT_TRUE(d.finished);

  const SessionResult& r = hs.result();
  EXPECT_EQ(r.outcome, Outcome::measuring);
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.device.device_id, 0x0E300123u);
  EXPECT_EQ(r.device.device_id_hex(), "0E300123");
  EXPECT_EQ(r.device.product_code, "MTi-1-8A7G6");
  EXPECT_EQ(r.device.firmware_text(), "1.2.3");
  EXPECT_EQ(r.device.output, o.output);
  EXPECT_EQ(r.mtdata2_skipped, 202u);
  EXPECT_FALSE(hs.deadline());
}

TEST(Handshake, TheRequestedOutputIsTheDaemonsDefault) {
  const std::vector<xbus::OutputSetting> normal = output_settings(100.0, false, 1000.0);
  const std::vector<xbus::OutputSetting> expect_normal{{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x4020, 100},
                                                      {0x8020, 100},    {0xE020, 0xFFFF}};
  EXPECT_EQ(normal, expect_normal);
  const std::vector<xbus::OutputSetting> hr = output_settings(100.0, true, 1000.0);
  const std::vector<xbus::OutputSetting> expect_hr{{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x4040, 1000},
                                                  {0x8040, 1000},   {0xE020, 0xFFFF}};
  EXPECT_EQ(hr, expect_hr);
  EXPECT_EQ(describe(normal), "PacketCounter@every, SampleTimeFine@every, Acceleration@100Hz, RateOfTurn@100Hz, StatusWord@every");
  EXPECT_TRUE(validate_rate(100.0));
  ASSERT_FALSE(validate_rate(99.5));
  EXPECT_EQ(validate_rate(99.5).error().message, "must be a whole number of Hz");
  ASSERT_FALSE(validate_rate(0.0));
  EXPECT_EQ(validate_rate(0.0).error().message, "must be between 1 and 65534 Hz");
  EXPECT_EQ(validate_rate(0.0).error().kind, ErrorKind::invalid);
  SessionOptions bad;
  bad.set_baud = 12345;
  EXPECT_EQ(validate(bad).error().text(), "/set_baud: 12345 has no MTi baud code");
  EXPECT_EQ(validate(bad).error().member, &bad.set_baud);
  EXPECT_TRUE(validate(default_options()));
}

TEST(Handshake, IncrementsAskForDeltaVAndDeltaQAtTheOutputRate) {
  const std::vector<xbus::OutputSetting> inc = output_settings(200.0, false, 1000.0, xbus::InertialInput::increments);
  const std::vector<xbus::OutputSetting> expect{{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x4010, 200},
                                               {0x8030, 200},    {0xE020, 0xFFFF}};
  EXPECT_EQ(inc, expect);
  EXPECT_EQ(describe(inc), "PacketCounter@every, SampleTimeFine@every, DeltaV@200Hz, DeltaQ@200Hz, StatusWord@every");
  // high_rate is no part of it (the config rejects the pair): the increments at output_rate_hz
  EXPECT_EQ(output_settings(200.0, true, 1000.0, xbus::InertialInput::increments), expect);
  EXPECT_EQ(output_settings(100.0, false, 1000.0, xbus::InertialInput::rates), output_settings(100.0, false, 1000.0));
}

TEST(Handshake, LostAckIsRetriedAfterTheStepTimeout) {
  SessionOptions o = default_options();
  o.silent_retry = 0ms;  // the step_timeout retries alone (the quick resends: below)
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  d.take_sent();
  ASSERT_EQ(hs.deadline(), t0 + 1s);
  d.tick(t0 + 999ms);
  EXPECT_TRUE(d.take_sent().empty());
  EXPECT_EQ(hs.tries(), 1);
  d.tick(t0 + 1s);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  EXPECT_EQ(hs.tries(), 2);
  EXPECT_EQ(hs.deadline(), t0 + 2s);
  d.device(xbus::make_ack(xbus::mid::go_to_config), t0 + 1500ms);
  EXPECT_EQ(d.take_sent(), xbus::make_req_did());
  EXPECT_EQ(hs.step(), SessionStep::req_device_id);
  EXPECT_EQ(hs.tries(), 1);
  EXPECT_EQ(hs.deadline(), t0 + 2500ms);
}

TEST(Handshake, SilentDeviceFailsGoToConfigWithWhatToCheck) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  // On the silent line GoToConfig goes out every 0.1 s; the step keeps its budget of
  // 3 × 1 s and fails at its end, as without the quick resends.
  int ticks = 0;
  while (!d.finished && hs.deadline() && *hs.deadline() < t0 + 3s) {
    d.tick(*hs.deadline());
    ++ticks;
  }
  EXPECT_FALSE(d.finished);
  EXPECT_EQ(ticks, 29);
  EXPECT_EQ(hs.tries(), 3);
  EXPECT_EQ(hs.quick_resends(), 27);
  Bytes thirty;
  for (int i = 0; i < 30; ++i) thirty = cat({thirty, xbus::make_go_to_config()});
  EXPECT_EQ(d.take_sent(), thirty);
  EXPECT_EQ(hs.deadline(), t0 + 3s);
  d.tick(t0 + 3s);
  ASSERT_TRUE(d.finished);
  EXPECT_TRUE(d.take_sent().empty());
  const SessionResult& r = hs.result();
  EXPECT_EQ(r.outcome, Outcome::failed);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->step, SessionStep::go_to_config);
  EXPECT_EQ(r.error->kind, FailureKind::timeout);
  EXPECT_EQ(r.error->message,
            "GoToConfig: no ack after 3 tries of 1.0 s (and 27 more, every 0.1 s, while the line was silent) "
            "\u2014 is the device powered and at 115200 baud? is anything else holding the port?");
  // Nothing happens after the end.
  d.tick(t0 + 10s);
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  EXPECT_TRUE(d.take_sent().empty());
  EXPECT_EQ(hs.result().outcome, Outcome::failed);
}

TEST(Handshake, StreamingDeviceThatNeverAcksIsToldApartFromASilentOne) {
  SessionOptions o = default_options();
  o.step_tries = 2;
  o.step_timeout = 500ms;
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  Bytes frames;
  for (int i = 0; i < 7; ++i) test::append_mtdata2(frames, static_cast<std::uint16_t>(i));
  d.device(frames);
  d.tick(t0 + 500ms);
  d.tick(t0 + 1000ms);
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->message.rfind("GoToConfig: no ack after 2 tries of 0.5 s although 7 MTData2 frames arrived", 0), 0u)
      << hs.result().error->message;
  EXPECT_NE(hs.result().error->message.find("TX"), std::string::npos);
}

TEST(Handshake, GoToConfigIsResentQuicklyOnlyWhileTheLineIsSilent) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  ASSERT_EQ(hs.deadline(), t0 + 100ms);
  d.tick(t0 + 99ms);
  EXPECT_TRUE(d.take_sent().empty());
  d.tick(t0 + 100ms);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  EXPECT_EQ(hs.tries(), 1);  // a quick resend is no step_timeout try
  EXPECT_EQ(hs.quick_resends(), 1);
  EXPECT_EQ(hs.deadline(), t0 + 200ms);
  // A byte came back (not yet a frame): the device woke up. The GoToConfig sent while the
  // line was silent may have been lost, so one more follows; after it only the
  // step_timeout retry is left (a streaming device's ack may sit behind its stream).
  hs.on_bytes();
  EXPECT_EQ(hs.deadline(), t0 + 200ms);
  d.tick(t0 + 200ms);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  EXPECT_EQ(hs.quick_resends(), 2);
  EXPECT_EQ(hs.deadline(), t0 + 1s);
  d.tick(t0 + 300ms);
  EXPECT_TRUE(d.take_sent().empty());
  d.tick(t0 + 1s);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  EXPECT_EQ(hs.tries(), 2);
  EXPECT_EQ(hs.deadline(), t0 + 2s);
}

TEST(Handshake, AFrameStopsTheQuickResendsAndLaterStepsHaveNone) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  Bytes frames;
  test::append_mtdata2(frames, 1);
  d.device(frames, t0 + 10ms);
  EXPECT_EQ(hs.deadline(), t0 + 100ms);  // the one resend after the line woke up
  d.device(xbus::make_ack(xbus::mid::go_to_config), t0 + 20ms);
  ASSERT_EQ(hs.step(), SessionStep::req_device_id);
  EXPECT_EQ(hs.deadline(), t0 + 1020ms);  // ReqDID on a silent line: its step_timeout only
}

TEST(Handshake, AcksOfTheResentGoToConfigsDoNotConfuseTheLaterSteps) {
  // Three GoToConfig reach a device in config state (the ack of the first was slow): it
  // acks each. The handshake moves on at the first ack; the others arrive during ReqDID,
  // which waits for DeviceID and ignores them.
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  d.tick(t0 + 100ms);
  d.tick(t0 + 200ms);
  EXPECT_EQ(d.take_sent(), cat({xbus::make_go_to_config(), xbus::make_go_to_config(), xbus::make_go_to_config()}));
  const Bytes ack = xbus::make_ack(xbus::mid::go_to_config);
  d.device(cat({ack, ack, ack}), t0 + 250ms);
  EXPECT_EQ(hs.step(), SessionStep::req_device_id);
  answer_identity_and_output(d, o);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_measurement());
  d.device(xbus::make_ack(xbus::mid::go_to_measurement), t0 + 300ms);
  EXPECT_TRUE(d.finished);
  EXPECT_EQ(hs.result().outcome, Outcome::measuring);
}

/// A device that returns at `returned` (power-on), hears nothing but WakeUpAck until its
/// power-on window ends 0.5 s later, then streams (one MTData2 frame at the window's end
/// stands for the stream) and answers every request at once; the link comes up (the
/// session starts) `link_up` after its return. Returns when the session measured, from the
/// device's return. Virtual time, driven by the handshake's deadlines.
std::chrono::milliseconds served_after_return(const SessionOptions& o, std::chrono::milliseconds link_up) {
  const SessionClock::time_point returned = t0 - link_up;
  const SessionClock::time_point awake = returned + 500ms;
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  SessionClock::time_point now = t0;
  bool streaming = false;
  while (!d.finished) {
    if (!streaming && hs.deadline() && *hs.deadline() >= awake) {
      Bytes frame;
      test::append_mtdata2(frame, 1);
      d.device(frame, awake);
      streaming = true;
    }
    const Bytes sent = d.take_sent();
    if (now >= awake && !sent.empty()) {
      // Awake: answer what arrived now (GoToConfig, then each later step at once).
      xbus::FrameParser p;
      Bytes replies;
      p.feed(sent, [&](const xbus::Frame& f) {
        switch (f.mid) {
          case xbus::mid::go_to_config: replies = cat({replies, xbus::make_ack(f.mid)}); break;
          case xbus::mid::req_did: replies = cat({replies, xbus::make_device_id(0x0E300123)}); break;
          case xbus::mid::req_product_code: replies = cat({replies, xbus::make_product_code("MTi-1-8A7G6")}); break;
          case xbus::mid::req_fw_rev:
            replies = cat({replies, xbus::make_firmware_revision({1, 2, 3, std::nullopt, std::nullopt})});
            break;
          case xbus::mid::set_output_configuration: replies = cat({replies, xbus::make_output_configuration(o.output)}); break;
          case xbus::mid::go_to_measurement: replies = cat({replies, xbus::make_ack(f.mid)}); break;
          default: break;
        }
      });
      d.device(replies, now);
      continue;
    }
    if (!hs.deadline()) break;
    now = *hs.deadline();
    d.tick(now);
  }
  EXPECT_EQ(hs.result().outcome, Outcome::measuring);
  return std::chrono::duration_cast<std::chrono::milliseconds>(now - returned);
}

TEST(Handshake, ADeviceBackFromPowerOnIsServedSoonAfterItsWindow) {
  // The soak's reconnect: rimud opens the line 0.31 s after the device's return, inside its
  // 0.5 s power-on window, so the first GoToConfig is lost.
  const SessionOptions o = default_options();
  EXPECT_EQ(served_after_return(o, 310ms), 510ms);
  for (const auto link_up : {0ms, 100ms, 250ms, 499ms})
    EXPECT_LE(served_after_return(o, link_up), 500ms + o.silent_retry) << link_up.count();
  // Without the quick resends the retry waits the whole step_timeout: 1.31 s.
  SessionOptions slow = o;
  slow.silent_retry = 0ms;
  EXPECT_EQ(served_after_return(slow, 310ms), 1310ms);
}

TEST(Handshake, LaterStepTimeoutNamesTheStep) {
  SessionOptions o = default_options();
  o.step_tries = 1;
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  d.tick(t0 + 1s);
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->step, SessionStep::req_device_id);
  EXPECT_EQ(hs.result().error->message.rfind("ReqDID: no DeviceID reply after 1 try of 1.0 s", 0), 0u)
      << hs.result().error->message;
}

TEST(Handshake, Error41OnGoToMeasurementSaysTheBaudIsTooLow) {
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  answer_identity_and_output(d, o);
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_measurement());
  d.device(xbus::make_error(41));
  ASSERT_TRUE(d.finished);
  const SessionResult& r = hs.result();
  EXPECT_EQ(r.outcome, Outcome::failed);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->kind, FailureKind::device_error);
  EXPECT_EQ(r.error->step, SessionStep::go_to_measurement);
  EXPECT_EQ(r.error->device_error, 41);
  EXPECT_EQ(r.error->message.rfind("GoToMeasurement: the device answered Error 41 (data overflow: the baud rate is "
                                   "too low for the configured output) \u2014 raise device.set_baud",
                                   0),
            0u)
      << r.error->message;
}

TEST(Handshake, Error53OnSetOutputConfigurationNamesTheOutput) {
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  d.device(xbus::make_device_id(0x0E300123));
  d.device(xbus::make_product_code("MTi-1-8A7G6"));
  d.device(xbus::make_firmware_revision({1, 2, 3, 4u, 5u}));
  d.device(xbus::make_error(53));
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->step, SessionStep::set_output_configuration);
  EXPECT_EQ(hs.result().error->device_error, 53);
  EXPECT_NE(hs.result().error->message.find("output-configuration error"), std::string::npos);
  EXPECT_NE(hs.result().error->message.find("Acceleration@100Hz"), std::string::npos);
}

TEST(Handshake, ErrorWhileStreamingBeforeTheGoToConfigAckIsNotTheAnswer) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  d.take_sent();
  d.device(cat({xbus::make_error(41), xbus::make_ack(xbus::mid::go_to_config)}));
  EXPECT_FALSE(d.finished);
  EXPECT_EQ(hs.step(), SessionStep::req_device_id);
  EXPECT_EQ(d.take_sent(), xbus::make_req_did());
}

TEST(Handshake, WrongEchoFailsWithoutRetry) {
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  answer_identity(d);
  std::vector<xbus::OutputSetting> echoed = o.output;
  echoed[2].frequency = 50;  // the device took another rate
  d.device(xbus::make_output_configuration(echoed));
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->kind, FailureKind::wrong_echo);
  EXPECT_NE(hs.result().error->message.find("Acceleration@50Hz"), std::string::npos) << hs.result().error->message;
}

TEST(Handshake, EchoWithZeroForEveryPacketIsAccepted) {
  const SessionOptions o = default_options();
  Handshake hs(o);
  Driver d(hs);
  d.take(hs.start(t0));
  EXPECT_EQ(d.take_sent(), xbus::make_go_to_config());
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  answer_identity(d);
  std::vector<xbus::OutputSetting> echoed = o.output;
  echoed[0].frequency = 0;
  d.device(xbus::make_output_configuration(echoed));
  EXPECT_FALSE(d.finished);
  EXPECT_EQ(hs.step(), SessionStep::go_to_measurement);
}

TEST(Handshake, BadIdentityReplyFails) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  const std::uint8_t three[3] = {1, 2, 3};
  d.device(xbus::make_frame(xbus::mid::device_id, three));
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->kind, FailureKind::bad_reply);
  EXPECT_EQ(hs.result().error->step, SessionStep::req_device_id);
}

TEST(Handshake, PassiveSessionSendsNothing) {
  SessionOptions o = default_options();
  o.configure = false;
  Handshake hs(o);
  const HandshakeOutput out = hs.start(t0);
  EXPECT_TRUE(out.finished);
  EXPECT_TRUE(out.send.empty());
  EXPECT_EQ(hs.result().outcome, Outcome::passive);
  EXPECT_TRUE(hs.result().ok());
  EXPECT_FALSE(hs.deadline());
  EXPECT_FALSE(hs.step());
}

TEST(Handshake, SetBaudrateEndsWithReopenAndTheSecondSessionMeasures) {
  SessionOptions o = default_options();
  o.set_baud = 921600;
  o.line_baud = 115200;
  {
    Handshake hs(o);
    ASSERT_EQ(hs.plan().back(), SessionStep::set_baudrate);
    Driver d(hs);
    d.take(hs.start(t0));
    d.take_sent();
    d.device(xbus::make_ack(xbus::mid::go_to_config));
    answer_identity_and_output(d, o);
    EXPECT_EQ(d.take_sent(), (Bytes{0xFA, 0xFF, 0x18, 0x01, 0x0A, 0xDE}));
    d.device(xbus::make_ack(xbus::mid::set_baudrate));
    ASSERT_TRUE(d.finished);
    EXPECT_EQ(hs.result().outcome, Outcome::reopen_needed);
    EXPECT_EQ(hs.result().reopen_baud, 921600u);
    EXPECT_EQ(hs.result().device.product_code, "MTi-1-8A7G6");
  }
  o.line_baud = 921600;
  Handshake again(o);
  EXPECT_EQ(again.plan().back(), SessionStep::go_to_measurement);
  EXPECT_EQ(std::count(again.plan().begin(), again.plan().end(), SessionStep::set_baudrate), 0);
  o.line_baud = 0;  // tcp: no SetBaudrate
  Handshake tcp(o);
  EXPECT_EQ(std::count(tcp.plan().begin(), tcp.plan().end(), SessionStep::set_baudrate), 0);
}

TEST(Handshake, WakeUpIsAcknowledgedAndTheHandshakeStartsOver) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  d.take_sent();
  d.device(xbus::make_ack(xbus::mid::go_to_config));
  d.take_sent();
  d.device(xbus::make_wake_up());
  EXPECT_EQ(d.take_sent(), cat({xbus::make_wake_up_ack(), xbus::make_go_to_config()}));
  EXPECT_EQ(hs.step(), SessionStep::go_to_config);
  for (int i = 0; i < 3; ++i) d.device(xbus::make_wake_up());
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(hs.result().error);
  EXPECT_EQ(hs.result().error->kind, FailureKind::device_reset);
}

TEST(Handshake, FramesFromAnotherBusIdAreIgnored) {
  Handshake hs(default_options());
  Driver d(hs);
  d.take(hs.start(t0));
  d.take_sent();
  d.device(xbus::make_frame(xbus::mid::go_to_config_ack, {}, 0x01));
  EXPECT_EQ(hs.step(), SessionStep::go_to_config);
  EXPECT_TRUE(d.take_sent().empty());
}

TEST(Handshake, WithoutOutputSettingsTheOutputIsLeftAlone) {
  SessionOptions o = default_options();
  o.output.clear();
  Handshake hs(o);
  EXPECT_EQ(std::count(hs.plan().begin(), hs.plan().end(), SessionStep::set_output_configuration), 0);
}

}  // namespace
}  // namespace rimu::session
