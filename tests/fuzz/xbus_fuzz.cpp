// libFuzzer target for the Xbus codec: framing, MTData2 decoding, stream decoding, JSON.
//
// Input layout: two control bytes, then the byte stream. The control bytes seed the chunk
// sizes the stream is fed in (1 byte up to about 2 KiB), so boundaries fall everywhere.
// Invariants checked (a violation aborts, which libFuzzer reports as a crash):
//  - every emitted frame starts with 0xFA, passes its checksum and has the announced size;
//  - frames come in stream order without overlapping;
//  - chunked parsing gives exactly the frames and counters of one-shot parsing;
//  - every byte is accounted for: frame bytes + skipped == bytes fed;
//  - the typed MTData2 decode succeeds exactly when the item walk and every item do;
//  - the stream decoder sees the same frames as the parser.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "drivers/xbus/decode_json.hpp"
#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/frame_writer.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace {

using namespace rimu::xbus;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "xbus_fuzz invariant violated: %s\n", what);
  std::abort();
}

void check(bool ok, const char* what) {
  if (!ok) fail(what);
}

struct Seen {
  std::uint64_t offset;
  std::uint8_t bid;
  std::uint8_t mid;
  std::vector<std::uint8_t> payload;
  bool operator==(const Seen&) const = default;
};

/// Checks one emitted frame and records it.
struct Collector {
  std::vector<Seen> frames;
  std::uint64_t frame_bytes = 0;
  std::uint64_t next_free = 0;  ///< first offset after the previous frame

  void operator()(const Frame& f) {
    check(!f.bytes.empty() && f.bytes[0] == preamble, "frame does not start with 0xFA");
    check(f.bytes.size() == frame_size(f.payload.size()) ||
              (f.payload.size() <= max_standard_payload &&
               f.bytes.size() == f.payload.size() + extended_header_size + 1),
          "frame size does not match its payload");
    check(byte_sum(f.bytes.data() + 1, f.bytes.size() - 1) == 0, "emitted frame fails checksum");
    check(f.payload.size() <= default_max_payload, "payload above the maximum");
    check(f.payload.data() >= f.bytes.data() &&
              f.payload.data() + f.payload.size() < f.bytes.data() + f.bytes.size(),
          "payload outside the frame");
    check(f.bid == f.bytes[1] && f.mid == f.bytes[2], "bid/mid differ from the bytes");
    check(f.offset >= next_free, "frames overlap or go backwards");
    next_free = f.offset + f.bytes.size();
    frame_bytes += f.bytes.size();
    frames.push_back({f.offset, f.bid, f.mid, {f.payload.begin(), f.payload.end()}});
    if (f.mid == mtdata2_mid) check_mtdata2(f.payload);
    std::string json;
    append_frame_json(json, f);
    check(!json.empty() && json.back() == '\n', "JSON line not terminated");
  }

  static void check_mtdata2(std::span<const std::uint8_t> payload) {
    Mtdata2Sample sample;
    const auto typed = decode_mtdata2(payload, sample);
    bool items_ok = true;
    std::size_t calls = 0;
    const auto layout = walk_mtdata2(payload, [&](const Mtdata2Item& item) {
      ++calls;
      check(item.data.data() >= payload.data() &&
                item.data.data() + item.data.size() <= payload.data() + payload.size(),
            "item outside the payload");
      items_ok = decode_item(item).has_value() && items_ok;
    });
    check(layout || calls == 0, "walk called back on a bad layout");
    check(typed.has_value() == (layout.has_value() && items_ok),
          "typed decode and item walk disagree");
    if (typed) check(*typed == *layout, "item counts disagree");
    if (!typed) check(!typed.error().what().empty(), "error without a reason");
  }
};

struct NullSink final : StreamSink {
  std::uint64_t samples = 0;
  std::uint64_t edges = 0;
  std::uint64_t others = 0;
  void on_sample(const rimu::ImuSample&) override { ++samples; }
  void on_edge(const rimu::ReedEdge& e) override {
    ++edges;
    (void)e;
  }
  void on_message(const Frame&) override { ++others; }
  void on_rejected(const Frame&, std::string_view reason) override {
    check(!reason.empty(), "rejected without a reason");
    ++others;
  }
};

/// Chunk sizes from a small xorshift generator seeded by the control bytes.
class Chunker {
 public:
  Chunker(std::uint8_t a, std::uint8_t b) : state_(0x9E3779B9u ^ (a << 8) ^ b), max_(1u + b * 8u) {}
  std::size_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return 1 + state_ % max_;
  }

 private:
  std::uint32_t state_;
  std::uint32_t max_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::span<const std::uint8_t> stream(data + 2, size - 2);

  FrameParser whole;
  Collector one;
  whole.feed(stream, [&](const Frame& f) { one(f); });
  whole.finish([&](const Frame& f) { one(f); });

  FrameParser chunked;
  Collector many;
  NullSink sink;
  StreamDecoder decoder(sink);
  Chunker chunker(data[0], data[1]);
  for (std::size_t pos = 0; pos < stream.size();) {
    const std::size_t n = std::min(chunker.next(), stream.size() - pos);
    const auto piece = stream.subspan(pos, n);
    chunked.feed(piece, [&](const Frame& f) { many(f); });
    decoder.feed(piece);
    pos += n;
  }
  chunked.finish([&](const Frame& f) { many(f); });
  decoder.finish();

  check(one.frames == many.frames, "chunked parse differs from one-shot parse");
  const auto& a = whole.counters();
  const auto& b = chunked.counters();
  check(a.frames == b.frames && a.bad_checksum == b.bad_checksum && a.oversize == b.oversize &&
            a.truncated == b.truncated && a.resyncs == b.resyncs &&
            a.bytes_skipped == b.bytes_skipped,
        "chunked counters differ from one-shot counters");
  check(a.bytes == stream.size() && one.frame_bytes + a.bytes_skipped == a.bytes,
        "bytes not accounted for");
  check(chunked.pending() == 0 && whole.pending() == 0, "bytes left pending after finish");
  check(decoder.frame_counters().frames == a.frames, "stream decoder saw other frames");
  check(sink.samples + sink.edges + sink.others == a.frames, "stream decoder lost frames");
  return 0;
}
