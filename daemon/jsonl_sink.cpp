#include "daemon/jsonl_sink.hpp"

namespace rimu {

void JsonlSink::send(publish::Stream stream, std::string_view message) {
  if (!has_receivers(stream)) return;
  std::fwrite(message.data(), 1, message.size(), out_);
  std::fputc('\n', out_);
  ++lines_;
}

}  // namespace rimu
