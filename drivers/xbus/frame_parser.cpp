#include "drivers/xbus/frame_parser.hpp"

#include <algorithm>

namespace rimu::xbus {

FrameParser::FrameParser(FrameParserOptions options)
    : max_payload_(std::min(options.max_payload, std::size_t{0xFFFF})),
      buf_(extended_header_size + max_payload_ + 1) {}

void FrameParser::reset() {
  pending_ = old_ = emitted_ = 0;
  pending_offset_ = offset_ = 0;
  skipping_ = false;
  counters_ = {};
}

std::size_t FrameParser::bytes_wanted() const {
  if (pending_ == 0) return 0;
  const Candidate c = inspect(buf_.data(), pending_, max_payload_);
  return c.verdict == Verdict::need_more ? c.total - pending_ : 1;
}

void FrameParser::note_consumed(std::size_t bytes, std::size_t frames) {
  if (frames == 0) return;
  counters_.bytes += bytes;
  counters_.frames += frames;
  offset_ += bytes;
  skipping_ = false;
}

void FrameParser::stash(const std::uint8_t* p, std::size_t n, std::uint64_t offset) {
  // n < the candidate's size <= buf_.size(): inspect() said need_more.
  std::memcpy(buf_.data(), p, n);
  pending_ = n;
  old_ = 0;
  pending_offset_ = offset;
}

void FrameParser::restart_pending_at(std::size_t from) {
  std::uint8_t* const b = buf_.data();
  const void* fa = from < old_ ? std::memchr(b + from, preamble, old_ - from) : nullptr;
  const std::size_t k =
      fa != nullptr ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(fa) - b) : old_;
  skip(k - std::min(k, from));
  std::memmove(b, b + k, old_ - k);
  old_ -= k;
  pending_ = old_;  // bytes taken from the current chunk are dropped: they get rescanned
  pending_offset_ += k;
}

bool FrameParser::step_pending(std::span<const std::uint8_t> chunk, std::size_t& pos, Frame& out,
                               bool at_end) {
  if (emitted_ != 0) {
    const std::size_t t = emitted_;
    emitted_ = 0;
    if (t >= old_) {  // the frame ended in the current chunk: continue there in place
      pos = t - old_;
      pending_ = old_ = 0;
      return false;
    }
    restart_pending_at(t);  // the frame ended inside old bytes: look at the rest of them
  }
  while (pending_ != 0) {
    // buf_[0] is a 0xFA; buf_[0..old_) came from earlier chunks, buf_[old_..pending_) are
    // chunk[0..pending_ - old_).
    Candidate c = inspect(buf_.data(), pending_, max_payload_);
    while (c.verdict == Verdict::need_more && !at_end) {
      const std::size_t want = c.total - pending_;
      const std::size_t taken = pending_ - old_;
      const std::size_t take = std::min(want, chunk.size() - taken);
      std::memcpy(buf_.data() + pending_, chunk.data() + taken, take);
      pending_ += take;
      if (take < want) {  // the whole chunk is now pending
        pos = chunk.size();
        return false;
      }
      c = inspect(buf_.data(), pending_, max_payload_);
    }
    if (c.verdict == Verdict::ok) {
      out.offset = pending_offset_;
      out.bid = buf_[1];
      out.mid = buf_[2];
      out.payload = {buf_.data() + c.header, c.length};
      out.bytes = {buf_.data(), c.total};
      ++counters_.frames;
      skipping_ = false;
      emitted_ = c.total;
      return true;
    }
    count_failure(c.verdict);
    skip(1);
    restart_pending_at(1);
  }
  pos = 0;
  return false;
}

}  // namespace rimu::xbus
