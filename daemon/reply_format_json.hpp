#pragma once
// The replies of the control socket in the message formats of message_format.hpp.
#include <functional>
#include <string>

#include "daemon/publish/reply_format.hpp"

namespace rimu {

class JsonReplyFormat final : public publish::ReplyFormat {
 public:
  /// `status` gives the current status message text.
  explicit JsonReplyFormat(std::function<std::string()> status) : status_(std::move(status)) {}

  std::string error(std::string_view code, std::string_view msg) const override;
  std::string ack(const publish::Request& request, bool detail) const override;
  std::string version() const override;
  std::string status() const override { return status_(); }

 private:
  std::function<std::string()> status_;
};

}  // namespace rimu
