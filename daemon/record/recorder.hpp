#pragma once
// The recorder: the input byte stream (as the decoder saw it, host edges spliced in as
// bridge frames) into rotating files, on its own thread, off the hot path. The I/O thread
// writes through the ByteSink side: bytes are gathered into fixed-size chunks and handed
// over through a bounded lock-free queue; a full queue drops the chunk and counts it
// (PipelineStats::record_drops) — the recording then has a hole, the pipeline never waits.
#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "daemon/record/event_queue.hpp"
#include "daemon/pipeline/byte_sink.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"
#include "daemon/record/rotating_file.hpp"

namespace rimu::record {

/// One piece of the stream in the queue.
struct RecordChunk {
  static constexpr std::size_t capacity = 4096;
  std::uint32_t size = 0;
  std::array<std::uint8_t, capacity> bytes{};
};

class Recorder final : public pipeline::ByteSink {
 public:
  /// `queue_chunks` bounds the memory (chunks of 4 KiB). Starts the thread.
  Recorder(RotatingFileOptions file, std::size_t queue_chunks, pipeline::PipelineStats& stats);
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // pipeline::ByteSink — the producer side, on the I/O thread only.
  void write(std::span<const std::uint8_t> bytes) override;
  void flush() override;

  /// Writes what is queued, closes the file (flush + fsync) and joins the thread. The
  /// producer must have stopped. Idempotent.
  void stop();

  /// Written so far (racy snapshot from other threads).
  std::uint64_t bytes_written() const { return written_.load(std::memory_order_relaxed); }

 private:
  void run();
  void hand_over();

  RotatingFile file_;  ///< touched by the thread only (and by stop() after the join)
  EventQueue<RecordChunk> queue_;
  pipeline::PipelineStats& stats_;
  RecordChunk staging_;  ///< the producer's chunk being filled
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> written_{0};
  std::thread thread_;
};

}  // namespace rimu::record
