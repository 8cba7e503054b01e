// The hot path allocates nothing per sample: bytes → the Pipeline (InputStage → CoreStage →
// OutputStage, imu and imu_raw formatted) → a MessageSink, as on rimud's I/O thread,
// counted with a replaced global operator new over a steady stretch of the stream (after
// the first samples have sized every buffer).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "daemon/pipeline/pipeline.hpp"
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

/// Counts what the output stage formats (the Publisher's place), keeping nothing.
struct CountingSink final : MessageSink {
  std::size_t formatted = 0, raw_formatted = 0, bytes = 0;
  bool has_receivers(publish::Stream s) const override {
    return s == publish::Stream::imu || s == publish::Stream::imu_raw;
  }
  void send(publish::Stream s, std::string_view m) override {
    bytes += m.size();
    if (s == publish::Stream::imu) ++formatted;
    if (s == publish::Stream::imu_raw) ++raw_formatted;
  }
};

struct NullTap final : ByteSink {
  std::size_t n = 0;
  void write(std::span<const std::uint8_t> b) override { n += b.size(); }
};

TEST(HotPath, NoAllocationPerSampleInSteadyState) {
  const std::vector<std::uint8_t> stream = test::synthetic_stream(3000, 100.0, 0, true);
  CountingSink out;
  PipelineStats stats;
  LiveSummary summary;
  NullTap tap;
  PipelineOptions o;
  o.rm.mode = RmMode::continuous;
  Pipeline pipeline(o, out, stats, summary, &tap);
  pipeline.set_raw_wanted(true);  // imu_raw too: a second message a sample
  const auto run = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; i += 97) {
      const std::size_t n = std::min<std::size_t>(97, to - i);
      pipeline.input().feed(std::span<const std::uint8_t>(stream.data() + i, n), ArrivalTime::now());
    }
  };
  pipeline.link_up("test");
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
