#include "daemon/record/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace rimu::record {

namespace {
constexpr auto flush_period = std::chrono::seconds(1);
}

Recorder::Recorder(RotatingFileOptions file, std::size_t queue_chunks, pipeline::PipelineStats& stats)
    : file_(std::move(file)), queue_(queue_chunks), stats_(stats), thread_([this] { run(); }) {}

Recorder::~Recorder() { stop(); }

void Recorder::write(std::span<const std::uint8_t> bytes) {
  while (!bytes.empty()) {
    const std::size_t n = std::min(bytes.size(), RecordChunk::capacity - staging_.size);
    std::memcpy(staging_.bytes.data() + staging_.size, bytes.data(), n);
    staging_.size += static_cast<std::uint32_t>(n);
    bytes = bytes.subspan(n);
    if (staging_.size == RecordChunk::capacity) hand_over();
  }
}

void Recorder::flush() {
  if (staging_.size > 0) hand_over();
}

void Recorder::hand_over() {
  if (!queue_.push(staging_)) pipeline::PipelineStats::add(stats_.record_drops);
  staging_.size = 0;
}

void Recorder::run() {
  auto last_flush = std::chrono::steady_clock::now();
  bool dirty = false;
  const auto write_all = [&] {
    queue_.consume_all([&](const RecordChunk& c) {
      if (file_.write(std::span<const std::uint8_t>(c.bytes.data(), c.size))) {
        written_.fetch_add(c.size, std::memory_order_relaxed);
      } else {
        pipeline::PipelineStats::add(stats_.record_errors);
      }
      dirty = true;
    });
  };
  for (;;) {
    write_all();
    const auto now = std::chrono::steady_clock::now();
    if (dirty && now - last_flush >= flush_period) {
      file_.flush();
      dirty = false;
      last_flush = now;
    }
    if (stopping_.load(std::memory_order_acquire)) break;
    queue_.bell().arm();
    if (queue_.empty()) queue_.bell().wait(std::chrono::milliseconds(250));
  }
  write_all();  // what came in before stop
  file_.close();
}

void Recorder::stop() {
  if (!thread_.joinable()) return;
  flush();
  stopping_.store(true, std::memory_order_release);
  queue_.bell().wake();
  thread_.join();
}

}  // namespace rimu::record
