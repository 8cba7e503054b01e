#pragma once
// `rimud --replay`'s MessageSink: every message as one line of a file — of every stream,
// `imu_raw` only when asked for (`--raw`).
#include <cstdint>
#include <cstdio>

#include "daemon/message_sink.hpp"

namespace rimu {

class JsonlSink final : public MessageSink {
 public:
  /// Writes to `out` (not owned; the caller flushes and closes it); `imu_raw` messages too
  /// when `raw`.
  explicit JsonlSink(std::FILE* out, bool raw = false) : out_(out), raw_(raw) {}

  bool has_receivers(publish::Stream s) const override { return raw_ || s != publish::Stream::imu_raw; }
  void send(publish::Stream stream, std::string_view message) override;

  /// Lines written so far.
  std::uint64_t lines() const { return lines_; }

 private:
  std::FILE* out_;
  bool raw_;
  std::uint64_t lines_ = 0;
};

}  // namespace rimu
