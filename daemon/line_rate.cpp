#include "daemon/line_rate.hpp"

namespace rimu {

LineRate::LineRate(std::uint32_t configured_baud, std::uint32_t set_baud, bool serial)
    : configured_(serial ? configured_baud : 0),
      wanted_(serial ? set_baud : 0),
      line_baud_(configured_),
      set_baud_(wanted_) {}

bool LineRate::switched(std::uint32_t baud, std::string& why) {
  if (line_baud_ == 0) {
    set_baud_ = 0;
    why = "the device switched to " + std::to_string(baud) +
          " baud (device.set_baud), but this link is not a serial line rimud can reopen at another rate: "
          "set device.set_baud to 0 and the rate on the bridge";
    return false;
  }
  ++switches_;
  line_baud_ = baud;
  return true;
}

std::string LineRate::failed(const session::SessionError& e) {
  if (configured_ == 0) return {};
  if (e.step == session::SessionStep::set_baudrate && e.kind == session::FailureKind::device_error) {
    set_baud_ = 0;
    return "the device refused SetBaudrate " + std::to_string(wanted_) +
           " baud: not asking again (device.set_baud ignored until rimud restarts); the line stays at " +
           std::to_string(line_baud_) + " baud";
  }
  if (e.step != session::SessionStep::go_to_config || e.kind != session::FailureKind::timeout) return {};
  // The device was not heard at all at this rate.
  if (line_baud_ != configured_) {
    std::string note = "no answer at " + std::to_string(line_baud_) + " baud: trying the configured " +
                       std::to_string(configured_) + " baud again";
    line_baud_ = configured_;
    if (switches_ >= max_switches) {
      set_baud_ = 0;
      note += "; the device acked SetBaudrate " + std::to_string(switches_) + " times without answering at " +
              std::to_string(wanted_) + " baud: device.set_baud is no longer applied";
    }
    return note;
  }
  if (set_baud_ != 0 && set_baud_ != configured_) {
    line_baud_ = set_baud_;
    return "no answer at " + std::to_string(configured_) + " baud: trying " + std::to_string(set_baud_) +
           " baud (device.set_baud: an earlier switch may have left the device there)";
  }
  return {};
}

}  // namespace rimu
