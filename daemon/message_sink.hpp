#pragma once
// Where the output stage's messages go: the live daemon's Publisher (UDP fan-out to
// subscribers and destinations, daemon/publish/publisher.hpp) or `rimud --replay`'s
// JSON-lines file (daemon/jsonl_sink.hpp). The output stage (daemon/pipeline/output_stage.hpp)
// formats each message once and hands it here.
#include <string_view>

#include "daemon/publish/stream_set.hpp"
#include "daemon/status_facts.hpp"

namespace rimu {

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  /// Whether a message of `stream` would go anywhere (formatting is skipped otherwise).
  virtual bool has_receivers(publish::Stream stream) const = 0;
  /// One message (valid during the call only).
  virtual void send(publish::Stream stream, std::string_view message) = 0;
  /// The receiving end's part of `status`: subscribers and sends; the live daemon also its
  /// control-socket counters and the host time (StatusFacts::service). Offline: nothing.
  virtual void add_status_facts(StatusFacts& facts) const { (void)facts; }
};

}  // namespace rimu
