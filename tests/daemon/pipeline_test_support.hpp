#pragma once
// Synthetic Xbus streams, capturing sinks and the stages wired as the Pipeline wires them,
// for the pipeline stage tests.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "daemon/live_summary.hpp"
#include "daemon/message_sink.hpp"
#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/host_clock.hpp"
#include "daemon/pipeline/input_stage.hpp"
#include "daemon/pipeline/output_stage.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "tests/support/mtdata2_frames.hpp"

namespace rimu::pipeline::test {

/// `n` MTData2 frames at `rate_hz` (SampleTimeFine from `stf0`), with a few garbage bytes
/// between some of them.
inline std::vector<std::uint8_t> synthetic_stream(int n, double rate_hz = 100.0, std::uint32_t stf0 = 0,
                                                  bool garbage = true) {
  std::vector<std::uint8_t> out;
  for (int k = 0; k < n; ++k) {
    const auto stf = static_cast<std::uint32_t>(stf0 + static_cast<std::uint32_t>(k * 10000.0 / rate_hz));
    rimu::test::append_mti_sample(out, static_cast<std::uint16_t>(k), stf, Eigen::Vector3d(0.01 * k, 0.0, 9.81),
                                  Eigen::Vector3d(0.0, 0.001 * k, 0.0));
    if (garbage && k % 37 == 5) {
      for (std::uint8_t b : {0x00, 0xFA, 0x13, 0xFF, 0x36}) out.push_back(b);
    }
  }
  return out;
}

/// Keeps every message (the MessageSink of the stage tests).
struct CaptureSink final : MessageSink {
  std::vector<std::pair<publish::Stream, std::string>> messages;
  bool imu = true;
  bool raw = true;
  bool has_receivers(publish::Stream s) const override {
    return s == publish::Stream::imu ? imu : s == publish::Stream::imu_raw ? raw : true;
  }
  void send(publish::Stream s, std::string_view m) override { messages.emplace_back(s, std::string(m)); }
  std::vector<nlohmann::json> all(publish::Stream s) const {
    std::vector<nlohmann::json> v;
    for (const auto& [stream, text] : messages)
      if (stream == s) v.push_back(nlohmann::json::parse(text));
    return v;
  }
  nlohmann::json last(publish::Stream s) const {
    for (auto it = messages.rbegin(); it != messages.rend(); ++it)
      if (it->first == s) return nlohmann::json::parse(it->second);
    return nullptr;
  }
  /// Index in `messages` of the first event named `name` (messages.size(): none).
  std::size_t event_at(const std::string& name) const {
    for (std::size_t i = 0; i < messages.size(); ++i)
      if (messages[i].first == publish::Stream::event && nlohmann::json::parse(messages[i].second).value("event", "") == name)
        return i;
    return messages.size();
  }
};

struct CaptureBytes final : ByteSink {
  std::vector<std::uint8_t> bytes;
  int flushes = 0;
  void write(std::span<const std::uint8_t> b) override { bytes.insert(bytes.end(), b.begin(), b.end()); }
  void flush() override { ++flushes; }
};

/// Samples and edges as the plain decoder produces them from `bytes`.
struct DecodedStream final : xbus::StreamSink {
  struct Item {
    bool edge = false;
    double t = 0;  ///< device time [s]
    bool closed = false;
    friend bool operator==(const Item&, const Item&) = default;
  };
  std::vector<Item> items;
  void on_sample(const ImuSample& s) override { items.push_back({false, to_seconds(s.t_ns), false}); }
  void on_edge(const ReedEdge& e) override { items.push_back({true, to_seconds(e.t_ns), e.closed}); }
  static std::vector<Item> of(std::span<const std::uint8_t> bytes, xbus::StreamDecoderOptions o = {}) {
    DecodedStream d;
    xbus::StreamDecoder dec(d, o);
    dec.feed(bytes);
    dec.finish();
    return d.items;
  }
};

/// What the input stage's decoder hands on, each sample stamped by the host clock as the
/// core stage stamps it.
struct StampingCapture final : xbus::StreamSink {
  explicit StampingCapture(HostClock& c) : clock(c) {}
  HostClock& clock;
  std::vector<DecodedStream::Item> items;
  std::vector<ImuSample> samples;
  std::vector<std::optional<double>> offsets;  ///< UNIX − device of each sample
  void on_sample(const ImuSample& s) override {
    offsets.push_back(clock.stamp(s.t_ns));
    samples.push_back(s);
    items.push_back({false, to_seconds(s.t_ns), false});
  }
  void on_edge(const ReedEdge& e) override { items.push_back({true, to_seconds(e.t_ns), e.closed}); }
};

/// The stages wired as the Pipeline wires them, each open to the test.
struct Stages {
  explicit Stages(const RmOptions& rm, bool host_clock = true, OutputStageOptions o = {"test", true},
                  double status_period_s = 0.0)
      : clock(host_clock),
        input({}, clock, nullptr),
        core(rm, clock, output, stats, nullptr, status_period_s),
        output(sink, Upstream{input, clock, core}, stats, summary, std::move(o)) {}
  CaptureSink sink;
  PipelineStats stats;
  LiveSummary summary;
  HostClock clock;
  InputStage input;
  CoreStage core;
  OutputStage output;
};

}  // namespace rimu::pipeline::test
