#pragma once
// The daemon's own counters, written by whichever thread sees the event (the recorder's
// thread, the I/O thread's core stage) and read on the I/O thread for `status` and
// `overflow` events and on the main thread by the watchdog: relaxed atomics, no locks.
#include <atomic>
#include <cstdint>

#include "daemon/status_facts.hpp"

namespace rimu::pipeline {

struct PipelineStats {
  std::atomic<std::uint64_t> record_drops{0};  ///< recorder queue full (chunks)
  std::atomic<std::uint64_t> record_errors{0}; ///< recorder write/open failures
  std::atomic<std::uint64_t> samples_in{0};    ///< samples the core has processed (written by the core only)

  static void add(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) { c.fetch_add(n, std::memory_order_relaxed); }
  static std::uint64_t get(const std::atomic<std::uint64_t>& c) { return c.load(std::memory_order_relaxed); }
  /// add() for a counter with one writer: a plain load and store, no locked instruction
  /// (the core stage counts every sample).
  static void bump(std::atomic<std::uint64_t>& c) {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  /// The recorder's drops for `status` (subscribers etc. are filled by the MessageSink).
  PipelineCounters snapshot() const {
    PipelineCounters c;
    c.record_drops = get(record_drops);
    return c;
  }
};

}  // namespace rimu::pipeline
