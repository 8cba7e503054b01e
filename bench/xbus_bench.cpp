// Xbus codec throughput on a >= 10 MB MTi-1-like stream: checksum-only scan (the floor),
// frame parser alone, full decode to ImuSample via the stream decoder, and the daemon's
// input stage (the decoder inside pipeline::InputStage, as rimud and rimud --replay run it).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/units.hpp"
#include "daemon/pipeline/input_stage.hpp"
#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace {

using namespace rimu::xbus;

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::size_t frames = 0;
};

/// 100 Hz MTi-1 output (PacketCounter, SampleTimeFine, Acceleration, RateOfTurn, StatusWord,
/// float32) on a platform turning at 150 deg/s, with a bridge edge frame every 20 frames.
const Stream& mti1_stream() {
  static const Stream s = [] {
    Stream out;
    out.bytes.reserve(11u << 20);
    std::mt19937 rng(42);
    std::normal_distribution<double> acc_noise(0.0, 0.012);
    std::normal_distribution<double> gyr_noise(0.0, 0.0012);
    Mtdata2Writer w;
    const double rate = 150.0 * rimu::deg_to_rad;
    std::uint32_t stf = 123456;
    std::uint16_t seq = 0;
    for (std::uint32_t i = 0; out.bytes.size() < (10u << 20) + 4096; ++i) {
      const double phase = rate * i * 0.01;
      const Eigen::Vector3d acc(0.02 + acc_noise(rng), -0.015 + acc_noise(rng),
                                9.806 + acc_noise(rng));
      const Eigen::Vector3d gyr(0.0007 * std::cos(phase) + gyr_noise(rng),
                                -0.0007 * std::sin(phase) + gyr_noise(rng), rate + gyr_noise(rng));
      w.clear();
      w.add_u16(xdi::packet_counter, static_cast<std::uint16_t>(i))
          .add_u32(xdi::sample_time_fine, stf)
          .add_vector(xdi::acceleration, acc)
          .add_vector(xdi::rate_of_turn, gyr)
          .add_u32(xdi::status_word, 0x00000003);
      w.append_frame_to(out.bytes);
      ++out.frames;
      stf += 100;
      if (i % 20 == 19) {
        append_bridge_edge_frame(out.bytes, BridgeEdge{seq++, static_cast<std::uint8_t>(seq & 1), 3500});
        ++out.frames;
      }
    }
    return out;
  }();
  return s;
}

void report(benchmark::State& state, const Stream& s) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
  state.counters["frames"] = static_cast<double>(s.frames);
  // Seconds per frame (printed in ns by Google Benchmark as an inverted rate).
  state.counters["ns_per_frame"] = benchmark::Counter(
      static_cast<double>(s.frames) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["MB/s"] = benchmark::Counter(
      static_cast<double>(s.bytes.size()) * static_cast<double>(state.iterations()) / 1e6,
      benchmark::Counter::kIsRate);
}

/// The floor: walk the frames by their length and verify each checksum, nothing else.
void BM_ChecksumScan(benchmark::State& state) {
  const Stream& s = mti1_stream();
  for (auto _ : state) {
    const std::uint8_t* p = s.bytes.data();
    const std::size_t n = s.bytes.size();
    std::size_t pos = 0;
    std::size_t good = 0;
    while (pos + standard_header_size <= n) {
      if (p[pos] != preamble) {
        const void* fa = std::memchr(p + pos, preamble, n - pos);
        if (fa == nullptr) break;
        pos = static_cast<std::size_t>(static_cast<const std::uint8_t*>(fa) - p);
        continue;
      }
      std::size_t header = standard_header_size;
      std::size_t len = p[pos + 3];
      if (len == extended_length) {
        header = extended_header_size;
        len = (std::size_t{p[pos + 4]} << 8) | p[pos + 5];
      }
      const std::size_t total = header + len + 1;
      if (pos + total > n) break;
      if (byte_sum(p + pos + 1, total - 1) == 0) {
        ++good;
        pos += total;
      } else {
        ++pos;
      }
    }
    benchmark::DoNotOptimize(good);
  }
  report(state, s);
}
BENCHMARK(BM_ChecksumScan)->Unit(benchmark::kMillisecond);

/// The frame parser alone, fed in 4 KiB chunks (as a serial read would deliver).
void BM_FrameParser(benchmark::State& state) {
  const Stream& s = mti1_stream();
  const auto chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    FrameParser parser;
    std::size_t mids = 0;
    for (std::size_t pos = 0; pos < s.bytes.size(); pos += chunk) {
      const std::size_t n = std::min(chunk, s.bytes.size() - pos);
      parser.feed(std::span(s.bytes.data() + pos, n), [&](const Frame& f) { mids += f.mid; });
    }
    benchmark::DoNotOptimize(mids);
    if (parser.counters().frames != s.frames) state.SkipWithError("frames lost");
  }
  report(state, s);
}
BENCHMARK(BM_FrameParser)->Arg(4096)->Arg(1 << 30)->Unit(benchmark::kMillisecond);

/// Counts what the decoder produces, taking batches the way the daemon's InputStage does.
struct CountingSink final : rimu::xbus::StreamSink {
  double t_sum = 0.0;
  double acc_sum = 0.0;
  std::size_t samples = 0;
  std::size_t edges = 0;
  void on_sample(const rimu::ImuSample& x) override {
    t_sum += static_cast<double>(x.t_ns);
    acc_sum += x.acc.z() + x.gyr.z();
    ++samples;
  }
  void on_samples(std::span<const rimu::ImuSample> xs) override {
    for (const rimu::ImuSample& x : xs) on_sample(x);
  }
  void on_edge(const rimu::ReedEdge& e) override {
    t_sum += static_cast<double>(e.t_ns);
    ++edges;
  }
};

/// Full ingest: framing + MTData2 decode (floats converted) + ImuSample / ReedEdge.
void BM_StreamDecoder(benchmark::State& state) {
  const Stream& s = mti1_stream();
  const auto chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    CountingSink sink;
    StreamDecoder decoder(sink);
    for (std::size_t pos = 0; pos < s.bytes.size(); pos += chunk) {
      const std::size_t n = std::min(chunk, s.bytes.size() - pos);
      decoder.feed(std::span(s.bytes.data() + pos, n));
    }
    benchmark::DoNotOptimize(sink.t_sum);
    benchmark::DoNotOptimize(sink.acc_sum);
    if (sink.samples + sink.edges != s.frames) state.SkipWithError("samples lost");
  }
  report(state, s);
}
BENCHMARK(BM_StreamDecoder)->Arg(4096)->Arg(1 << 30)->Unit(benchmark::kMillisecond);

/// Stands in for the core stage: takes the decoder's samples and edges as it does (stamped
/// by the host clock, off as in replay).
struct CountingCore final : rimu::xbus::StreamSink {
  explicit CountingCore(rimu::pipeline::HostClock& c) : clock(c) {}
  rimu::pipeline::HostClock& clock;
  double t_sum = 0.0;
  std::size_t samples = 0;
  std::size_t edges = 0;
  void on_sample(const rimu::ImuSample& s) override {
    benchmark::DoNotOptimize(clock.stamp(s.t_ns));
    t_sum += static_cast<double>(s.t_ns) + s.acc.z();
    ++samples;
  }
  void on_samples(std::span<const rimu::ImuSample> run) override {
    for (const rimu::ImuSample& s : run) on_sample(s);
  }
  void on_edge(const rimu::ReedEdge&) override { ++edges; }
};

/// The daemon's input path: pipeline::InputStage (its decoder handing samples and edges to
/// the core stage's place) without the host clock, as `rimud --replay` runs it.
void BM_InputStage(benchmark::State& state) {
  const Stream& s = mti1_stream();
  const auto chunk = static_cast<std::size_t>(state.range(0));
  rimu::pipeline::InputStageOptions options;
  for (auto _ : state) {
    rimu::pipeline::HostClock clock(false);
    CountingCore sink(clock);
    rimu::pipeline::InputStage stage(options, clock, nullptr);
    stage.link_up(sink);
    for (std::size_t pos = 0; pos < s.bytes.size(); pos += chunk) {
      const std::size_t n = std::min(chunk, s.bytes.size() - pos);
      stage.feed(std::span(s.bytes.data() + pos, n), rimu::pipeline::ArrivalTime{});
    }
    stage.finish_input();
    benchmark::DoNotOptimize(sink.t_sum);
    if (sink.samples + sink.edges != s.frames) state.SkipWithError("samples lost");
  }
  report(state, s);
}
BENCHMARK(BM_InputStage)->Arg(4096)->Arg(1 << 20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
