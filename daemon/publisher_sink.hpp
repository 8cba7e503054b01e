#pragma once
// The live daemon's MessageSink: the Publisher's fan-out, and for `status` its subscriber
// and control-socket counters and the host time (I/O thread only).
#include "daemon/message_sink.hpp"
#include "daemon/publish/publisher.hpp"

namespace rimu {

class PublisherSink final : public MessageSink {
 public:
  explicit PublisherSink(publish::Publisher& publisher) : publisher_(publisher) {}

  bool has_receivers(publish::Stream stream) const override { return publisher_.has_receivers(stream); }
  void send(publish::Stream stream, std::string_view message) override { publisher_.send(stream, message); }
  void add_status_facts(StatusFacts& facts) const override;

 private:
  publish::Publisher& publisher_;
};

}  // namespace rimu
