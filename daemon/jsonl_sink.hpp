#pragma once
// `rimud --replay`'s MessageSink: every message, of every stream, as one line of a file.
#include <cstdint>
#include <cstdio>

#include "daemon/message_sink.hpp"

namespace rimu {

class JsonlSink final : public MessageSink {
 public:
  /// Writes to `out` (not owned; the caller flushes and closes it).
  explicit JsonlSink(std::FILE* out) : out_(out) {}

  bool has_receivers(publish::Stream) const override { return true; }
  void send(publish::Stream stream, std::string_view message) override;

  /// Lines written so far.
  std::uint64_t lines() const { return lines_; }

 private:
  std::FILE* out_;
  std::uint64_t lines_ = 0;
};

}  // namespace rimu
