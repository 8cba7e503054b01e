#include "drivers/session/session_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/xbus/xdi.hpp"

namespace rimu::session {

std::vector<xbus::OutputSetting> output_settings(double output_rate_hz, bool high_rate, double high_rate_hz,
                                                 xbus::InertialInput inertial) {
  const bool increments = inertial == xbus::InertialInput::increments;
  high_rate = high_rate && !increments;
  const double hz = high_rate ? high_rate_hz : output_rate_hz;
  const auto rate = static_cast<std::uint16_t>(std::clamp(std::lround(hz), 1L, 0xFFFEL));
  const std::uint16_t acc = increments ? xbus::xdi::delta_v
                            : high_rate ? xbus::xdi::acceleration_hr
                                        : xbus::xdi::acceleration;
  const std::uint16_t gyr = increments ? xbus::xdi::delta_q
                            : high_rate ? xbus::xdi::rate_of_turn_hr
                                        : xbus::xdi::rate_of_turn;
  return {
      {xbus::xdi::packet_counter, xbus::every_packet},
      {xbus::xdi::sample_time_fine, xbus::every_packet},
      {acc, rate},
      {gyr, rate},
      {xbus::xdi::status_word, xbus::every_packet},
  };
}

Expected<void> validate_rate(double hz) {
  if (!std::isfinite(hz) || hz < 1.0 || hz > 65534.0) {
    return Error{ErrorKind::invalid, "", "must be between 1 and 65534 Hz"};
  }
  if (std::fabs(hz - std::round(hz)) > 1e-9) return Error{ErrorKind::invalid, "", "must be a whole number of Hz"};
  return {};
}

Expected<void> validate(const SessionOptions& o) {
  if (o.step_tries < 1) return Error::at(&o.step_tries, "/step_tries", "must be at least 1");
  if (o.step_timeout.count() <= 0) return Error::at(&o.step_timeout, "/step_timeout", "must be positive");
  if (o.silent_retry.count() < 0) return Error::at(&o.silent_retry, "/silent_retry", "must not be negative");
  if (o.set_baud != 0 && !xbus::baud_code_of_rate(o.set_baud)) {
    return Error::at(&o.set_baud, "/set_baud", std::to_string(o.set_baud) + " has no MTi baud code");
  }
  return {};
}

std::string describe(const std::vector<xbus::OutputSetting>& settings) {
  std::string s;
  for (const xbus::OutputSetting& e : settings) {
    if (!s.empty()) s += ", ";
    const char* name = xbus::xdi_name(e.xdi);
    if (name != nullptr) {
      s += name;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%04X", e.xdi);
      s += hex;
    }
    s += '@';
    if (e.frequency == xbus::every_packet || e.frequency == 0) {
      s += "every";
    } else {
      s += std::to_string(e.frequency) + "Hz";
    }
  }
  return s;
}

}  // namespace rimu::session
