#include "daemon/reply_format_json.hpp"

#include "daemon/message_format.hpp"

namespace rimu {

std::string JsonReplyFormat::error(std::string_view code, std::string_view msg) const {
  nlohmann::json j = error_message(code, msg);
  if (msg.empty()) j.erase("msg");
  return j.dump();
}

std::string JsonReplyFormat::ack(const publish::Request& request, bool detail) const {
  nlohmann::json j = ack_message(publish::to_string(request.cmd));
  if (detail && request.cmd == publish::Command::subscribe) {
    j["lease_s"] = request.lease_s;
    nlohmann::json streams = nlohmann::json::array();
    for (publish::Stream s : publish::all_streams)
      if (request.streams.has(s)) streams.push_back(publish::to_string(s));
    j["streams"] = std::move(streams);
  }
  return j.dump();
}

std::string JsonReplyFormat::version() const { return version_message().dump(); }

}  // namespace rimu
