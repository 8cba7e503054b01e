#include "drivers/session/session_result.hpp"

#include <cstdio>

namespace rimu::session {

std::string DeviceInfo::device_id_hex() const {
  char buf[24];
  if (device_id > 0xFFFFFFFFull) {
    std::snprintf(buf, sizeof buf, "%016llX", static_cast<unsigned long long>(device_id));
  } else {
    std::snprintf(buf, sizeof buf, "%08llX", static_cast<unsigned long long>(device_id));
  }
  return buf;
}

std::string DeviceInfo::firmware_text() const {
  std::string s = std::to_string(firmware.major) + "." + std::to_string(firmware.minor) + "." +
                  std::to_string(firmware.revision);
  if (firmware.build) s += " build " + std::to_string(*firmware.build);
  if (firmware.svn) s += " rev " + std::to_string(*firmware.svn);
  return s;
}

std::string DeviceInfo::summary() const {
  return (product_code.empty() ? std::string("device") : product_code) + " id " + device_id_hex() +
         " firmware " + firmware_text();
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::running: return "running";
    case Outcome::passive: return "passive";
    case Outcome::measuring: return "measuring";
    case Outcome::reopen_needed: return "reopen_needed";
    case Outcome::failed: return "failed";
  }
  return "?";
}

}  // namespace rimu::session
