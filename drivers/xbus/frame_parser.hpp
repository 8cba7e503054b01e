#pragma once
// Incremental Xbus frame parser: bytes in arbitrary chunks -> checksum-valid frames, once each.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/frame.hpp"

namespace rimu::xbus {

/// Settings of a FrameParser.
struct FrameParserOptions {
  /// Largest payload accepted; a longer announced length is "impossible" (counted in
  /// FrameParserCounters::oversize) and the search restarts after its 0xFA.
  std::size_t max_payload = default_max_payload;
};

/**
 * @brief What a FrameParser has seen.
 *
 * Every byte fed is, once decided, either part of an emitted frame or skipped:
 * `bytes == frame bytes + bytes_skipped + pending()`.
 */
struct FrameParserCounters {
  std::uint64_t bytes = 0;          ///< bytes fed
  std::uint64_t frames = 0;         ///< valid frames emitted
  std::uint64_t bad_checksum = 0;   ///< complete candidates whose checksum failed
  std::uint64_t oversize = 0;       ///< candidates announcing a payload above max_payload
  std::uint64_t truncated = 0;      ///< candidates cut off by the end of input (finish())
  std::uint64_t resyncs = 0;        ///< times sync was lost: runs of skipped bytes
  std::uint64_t bytes_skipped = 0;  ///< bytes that belong to no valid frame
};

/**
 * @brief Finds Xbus frames in a byte stream fed in chunks of any size.
 *
 * Frames that lie wholly inside a chunk are checked and handed out in place (no copy);
 * only a frame cut by a chunk boundary is copied into one fixed buffer of the maximum
 * frame size, allocated once in the constructor. Nothing is allocated per frame.
 *
 * Resynchronisation rule: a candidate starting at a 0xFA that fails (bad checksum,
 * impossible length, or input ending inside it) is dropped by one byte only: the search
 * restarts at the byte after that 0xFA, so a corrupt or truncated frame never swallows
 * the valid frame behind it. Any frame passing its checksum is emitted exactly once.
 *
 * @code
 * FrameParser parser;
 * parser.feed(chunk, [&](const Frame& f) { handle(f.mid, f.payload); });
 * parser.finish([&](const Frame& f) { handle(f.mid, f.payload); });  // at end of input
 * @endcode
 */
class FrameParser {
 public:
  explicit FrameParser(FrameParserOptions options = {});

  /**
   * @brief Parses the next chunk of the stream.
   *
   * @param chunk    the bytes following the previous chunk
   * @param on_frame called as on_frame(const Frame&) for each valid frame, in stream
   *                 order; the frame's spans are valid only during the call
   */
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> chunk, OnFrame&& on_frame);

  /**
   * @brief Declares the end of input: a pending incomplete candidate is counted as
   * truncated, and any complete frames behind its 0xFA are still emitted.
   */
  template <class OnFrame>
  void finish(OnFrame&& on_frame);

  /// Forgets pending bytes and zeroes the counters and the stream offset.
  void reset();

  const FrameParserCounters& counters() const { return counters_; }

  /// Bytes held back because they may start a frame not yet complete.
  std::size_t pending() const { return pending_; }

  /// How many more bytes decide the held-back candidate (0 when nothing is pending).
  std::size_t bytes_wanted() const;

  /**
   * @brief Accounts for `frames` valid frames, `bytes` in all, that a caller checked and
   * consumed itself in place of feeding them (a fast path for a known frame layout).
   *
   * Only allowed while nothing is pending; the counters and offset() move as if the bytes
   * had been fed.
   */
  void note_consumed(std::size_t bytes, std::size_t frames);

  /// Stream offset of the next byte to be fed.
  std::uint64_t offset() const { return offset_; }

  std::size_t max_payload() const { return max_payload_; }

 private:
  enum class Verdict : std::uint8_t { ok, need_more, oversize, bad_checksum };

  /// What the bytes p[0..n) (p[0] == 0xFA) are: `total` is the frame size when ok, the
  /// number of bytes needed to decide when need_more.
  struct Candidate {
    Verdict verdict;
    std::size_t header;
    std::size_t length;
    std::size_t total;
  };

  static Candidate inspect(const std::uint8_t* p, std::size_t n, std::size_t max_payload);

  /// Advances the pending (chunk-straddling) candidate; true when `out` holds a frame.
  /// On false, parsing continues in place at chunk[pos] if nothing is pending any more.
  bool step_pending(std::span<const std::uint8_t> chunk, std::size_t& pos, Frame& out,
                    bool at_end);

  /// Drops buf_[0..from) and moves the next 0xFA among the old pending bytes to the front.
  void restart_pending_at(std::size_t from);

  /// Keeps p[0..n) (a candidate's start) for the next chunk.
  void stash(const std::uint8_t* p, std::size_t n, std::uint64_t offset);

  void count_failure(Verdict v) {
    if (v == Verdict::oversize) {
      ++counters_.oversize;
    } else if (v == Verdict::bad_checksum) {
      ++counters_.bad_checksum;
    } else {
      ++counters_.truncated;
    }
  }

  void skip(std::size_t n) {
    if (n == 0) return;
    counters_.bytes_skipped += n;
    if (!skipping_) {
      skipping_ = true;
      ++counters_.resyncs;
    }
  }

  std::size_t max_payload_;
  std::vector<std::uint8_t> buf_;   ///< pending bytes, capacity = largest frame
  std::size_t pending_ = 0;         ///< bytes in buf_
  std::size_t old_ = 0;             ///< of which came from earlier chunks
  std::size_t emitted_ = 0;         ///< size of the frame just emitted from buf_
  std::uint64_t pending_offset_ = 0;  ///< stream offset of buf_[0]
  std::uint64_t offset_ = 0;        ///< stream offset of the current chunk's first byte
  bool skipping_ = false;           ///< inside a run of skipped bytes
  FrameParserCounters counters_;
};

// ---------------------------------------------------------------------------------------

inline FrameParser::Candidate FrameParser::inspect(const std::uint8_t* p, std::size_t n,
                                                   std::size_t max_payload) {
  if (n < standard_header_size) return {Verdict::need_more, 0, 0, standard_header_size};
  std::size_t header = standard_header_size;
  std::size_t length = p[3];
  if (length == extended_length) {
    if (n < extended_header_size) return {Verdict::need_more, 0, 0, extended_header_size};
    header = extended_header_size;
    length = load_be16(p + 4);
  }
  if (length > max_payload) return {Verdict::oversize, header, length, 0};
  const std::size_t total = header + length + 1;
  if (n < total) return {Verdict::need_more, header, length, total};
  if (byte_sum(p + 1, total - 1) != 0) return {Verdict::bad_checksum, header, length, total};
  return {Verdict::ok, header, length, total};
}

template <class OnFrame>
void FrameParser::feed(std::span<const std::uint8_t> chunk, OnFrame&& on_frame) {
  std::size_t pos = 0;
  if (pending_ != 0) {
    old_ = pending_;
    Frame f;
    while (step_pending(chunk, pos, f, false)) on_frame(static_cast<const Frame&>(f));
  }
  const std::uint8_t* const data = chunk.data();
  const std::size_t n = chunk.size();
  while (pos < n) {
    if (data[pos] != preamble) {
      const void* fa = std::memchr(data + pos, preamble, n - pos);
      const std::size_t next =
          fa != nullptr ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(fa) - data) : n;
      skip(next - pos);
      pos = next;
      if (pos == n) break;
    }
    const Candidate c = inspect(data + pos, n - pos, max_payload_);
    if (c.verdict == Verdict::ok) {
      Frame f;
      f.offset = offset_ + pos;
      f.bid = data[pos + 1];
      f.mid = data[pos + 2];
      f.payload = {data + pos + c.header, c.length};
      f.bytes = {data + pos, c.total};
      ++counters_.frames;
      skipping_ = false;
      on_frame(static_cast<const Frame&>(f));
      pos += c.total;
    } else if (c.verdict == Verdict::need_more) {
      stash(data + pos, n - pos, offset_ + pos);
      pos = n;
    } else {
      count_failure(c.verdict);
      skip(1);
      ++pos;
    }
  }
  counters_.bytes += n;
  offset_ += n;
}

template <class OnFrame>
void FrameParser::finish(OnFrame&& on_frame) {
  if (pending_ == 0) return;
  old_ = pending_;
  std::size_t pos = 0;
  Frame f;
  while (step_pending({}, pos, f, true)) on_frame(static_cast<const Frame&>(f));
}

}  // namespace rimu::xbus
