#pragma once
// rimu-sim --write-log FILE: when each stream frame was handed to the line, for measuring
// a reader's added latency (scripts/bench-live.sh). One text line per MTData2 or bridge
// edge frame, written once the write() that took its last byte returned:
//
//   S <SampleTimeFine> <end> <mono_ns> <real_ns> <after_ns>
//       an MTData2 frame (its sample's ticks)
//   E <level> <elapsed_us> <end> <mono_ns> <real_ns> <after_ns>
//       a bridge edge frame (1 closed, 0 open) and its elapsed_us: the edge is that many µs
//       after the sample of the last S line before it
//   C   a reader connected (offsets restart)
//
// `end` is the byte offset just past the frame in what the current reader was sent (its
// replies included), so a reader that forwards raw bytes can be matched too. mono_ns and
// real_ns are CLOCK_MONOTONIC and CLOCK_REALTIME just before that write() was called,
// after_ns CLOCK_REALTIME once it returned. Latencies count from real_ns: the write wakes
// the reader, which on a busy machine may run (and answer) before the writer reads the
// clock again, so after_ns can be later than what the reader did with the bytes.
#include <cstdint>
#include <cstdio>
#include <deque>
#include <string>

namespace rimu::sim {

class WriteLog {
 public:
  /// Opens `path` for writing; ok() says whether it could.
  explicit WriteLog(const std::string& path);
  ~WriteLog();
  WriteLog(const WriteLog&) = delete;
  WriteLog& operator=(const WriteLog&) = delete;

  bool ok() const { return file_ != nullptr && !failed_; }

  /// `n` bytes went into the transmit queue: a reply (no line), or a frame to log.
  void queued_reply(std::size_t n) { queued_ += n; }
  void queued_sample(std::size_t n, std::uint32_t sample_time_fine);
  void queued_edge(std::size_t n, bool closed, std::uint32_t elapsed_us);
  /// A write() is about to be called: reads the clocks.
  void writing();
  /// `n` bytes were written by the write() since writing(): logs the frames it completed.
  void written(std::size_t n);
  /// The queue was cleared (reader change); `connected`: a new reader starts (offset 0).
  void reset(bool connected);
  /// Flushes the file; false on a write error.
  bool flush();

 private:
  struct Pending {
    std::uint64_t end;
    std::uint32_t ticks;
    char kind;  // 'S' or 'E'
    std::uint8_t level;
  };
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::uint64_t queued_ = 0;   ///< bytes queued for this reader
  std::uint64_t written_ = 0;  ///< … of them written
  std::int64_t mono_ = 0;      ///< clocks before the current write()
  std::int64_t real_ = 0;
  std::deque<Pending> pending_;
};

}  // namespace rimu::sim
