// The hot path allocates nothing per sample: bytes → InputStage → CoreStage → imu and
// imu_raw formatting, each stage calling the next as on rimud's I/O thread, counted with a
// replaced global operator new over a steady stretch of the stream (after the first samples
// have sized every buffer).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "daemon/message_format.hpp"
#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/input_stage.hpp"
#include "tests/daemon/pipeline_test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (GCC cannot tell that free()
// matches the malloc() of the replaced operator new).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace rimu::pipeline {
namespace {

/// The core stage as the input stage's sink (LiveDaemon's CoreSink).
struct CoreSink final : InputSink {
  CoreStage* core = nullptr;
  bool push(const InputEvent& e) override {
    core->handle(e);
    return true;
  }
};

/// imu and imu_raw formatted as the output pump does.
struct FormatSink final : OutputSink {
  ImuFormatter imu;
  ImuRawFormatter raw;
  std::size_t formatted = 0, raw_formatted = 0, bytes = 0;
  bool push(const OutputEvent& e) override {
    if (const auto* o = std::get_if<ImuOut>(&e)) {
      bytes += imu.format(o->out, o->seq, o->host_time).size();
      ++formatted;
    } else if (const auto* r = std::get_if<ImuRawOut>(&e)) {
      bytes += raw.format(r->sample, r->seq, r->host_time).size();
      ++raw_formatted;
    }
    return true;
  }
};

struct NullTap final : ByteSink {
  std::size_t n = 0;
  void write(std::span<const std::uint8_t> b) override { n += b.size(); }
};

TEST(HotPath, NoAllocationPerSampleInSteadyState) {
  const std::vector<std::uint8_t> stream = test::synthetic_stream(3000, 100.0, 0, true);
  CoreSink in_sink;
  FormatSink out;
  PipelineStats stats;
  NullTap tap;
  RmOptions rm;
  rm.mode = RmMode::continuous;
  InputStage input({}, in_sink, stats, &tap);
  CoreStage core(rm, out, stats);
  in_sink.core = &core;
  core.set_raw_wanted(true);  // imu_raw too: a second message a sample
  const auto run = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; i += 97) {
      const std::size_t n = std::min<std::size_t>(97, to - i);
      input.feed(std::span<const std::uint8_t>(stream.data() + i, n), ArrivalTime::now());
    }
  };
  input.link_up("test");
  const std::size_t warm = stream.size() / 3;
  run(0, warm);
  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  const std::size_t formatted_before = out.formatted, raw_before = out.raw_formatted;
  run(warm, stream.size());
  const long during = g_allocations.load() - before;
  EXPECT_GT(out.formatted - formatted_before, 1500u);
  EXPECT_GT(out.raw_formatted - raw_before, 1500u);
  EXPECT_EQ(during, 0) << "allocations in the steady state of " << (out.formatted - formatted_before) << " samples";
  EXPECT_GT(out.bytes, 0u);
}

}  // namespace
}  // namespace rimu::pipeline
