#include "tools/rimu-sim/device_emulator.hpp"

#include <cstdio>
#include <utility>

#include "drivers/xbus/mtdata2_writer.hpp"

namespace rimu::sim {
namespace {

constexpr std::uint8_t error_invalid_message = 4;
constexpr std::uint8_t error_invalid_baud = 32;
constexpr std::uint8_t error_data_overflow = 41;

std::string settings_text(const std::vector<xbus::OutputSetting>& settings) {
  std::string s;
  for (const xbus::OutputSetting& e : settings) {
    char buf[48];
    const char* name = xbus::xdi_name(e.xdi);
    if (e.frequency == xbus::every_packet || e.frequency == 0) {
      std::snprintf(buf, sizeof buf, "%s%s@every", s.empty() ? "" : ", ", name != nullptr ? name : "?");
    } else {
      std::snprintf(buf, sizeof buf, "%s%s@%uHz", s.empty() ? "" : ", ", name != nullptr ? name : "?",
                    static_cast<unsigned>(e.frequency));
    }
    s += buf;
  }
  return s;
}

}  // namespace

const char* to_string(DeviceState s) {
  switch (s) {
    case DeviceState::waking: return "waking";
    case DeviceState::config: return "config";
    case DeviceState::measurement: return "measurement";
  }
  return "?";
}

DeviceEmulator::DeviceEmulator(OutputPlan defaults, double base_rate_hz, std::uint32_t baud, DeviceIdentity identity,
                               double wake_window_s)
    : defaults_(defaults),
      plan_(std::move(defaults)),
      base_rate_hz_(base_rate_hz),
      baud_(baud),
      identity_(std::move(identity)),
      wake_window_s_(wake_window_s) {}

std::vector<std::uint8_t> DeviceEmulator::power_on(double now) {
  plan_ = defaults_;
  state_ = DeviceState::waking;
  wake_until_ = now + wake_window_s_;
  return xbus::make_wake_up();
}

std::optional<double> DeviceEmulator::wake_deadline() const {
  if (state_ != DeviceState::waking) return std::nullopt;
  return wake_until_;
}

void DeviceEmulator::on_time(double now) {
  if (state_ == DeviceState::waking && now >= wake_until_) {
    state_ = DeviceState::measurement;
    note("no WakeUpAck: measurement state");
  }
}

std::string DeviceEmulator::take_note() { return std::exchange(note_, {}); }

void DeviceEmulator::note(std::string text) {
  if (!note_.empty()) note_ += "; ";
  note_ += text;
}

std::vector<std::uint8_t> DeviceEmulator::error(std::uint8_t code, std::string why) {
  ++counters_.errors;
  char buf[16];
  std::snprintf(buf, sizeof buf, "Error %u: ", static_cast<unsigned>(code));
  note(buf + why);
  return xbus::make_error(code);
}

std::vector<std::uint8_t> DeviceEmulator::on_frame(const xbus::Frame& f, double now) {
  on_time(now);
  if (f.bid != xbus::master_bid) return {};
  if (state_ == DeviceState::waking) {
    if (f.mid == xbus::mid::wake_up_ack) {
      ++counters_.requests;
      state_ = DeviceState::config;
      note("WakeUpAck: config state");
    }
    return {};  // booting: nothing else is heard
  }
  ++counters_.requests;
  const bool config = state_ == DeviceState::config;
  switch (f.mid) {
    case xbus::mid::go_to_config:
      if (config) return xbus::make_ack(f.mid);
      state_ = DeviceState::config;
      note("GoToConfig: config state");
      return xbus::make_ack(f.mid);
    case xbus::mid::go_to_measurement: return go_to_measurement();
    case xbus::mid::req_did: return xbus::make_device_id(identity_.device_id);
    case xbus::mid::req_product_code: return xbus::make_product_code(identity_.product_code);
    case xbus::mid::req_fw_rev: return xbus::make_firmware_revision(identity_.firmware);
    case xbus::mid::set_output_configuration:
      if (f.payload.empty()) return xbus::make_output_configuration(plan_.settings());
      if (!config) return error(error_invalid_message, "SetOutputConfiguration in measurement state");
      return set_output_configuration(f.payload);
    case xbus::mid::set_baudrate:
      if (f.payload.empty()) return xbus::make_baudrate_reply(xbus::baud_code_of_rate(baud_).value_or(0x02));
      if (!config) return error(error_invalid_message, "SetBaudrate in measurement state");
      return set_baudrate(f.payload);
    case xbus::mid::reset: {
      std::vector<std::uint8_t> out = xbus::make_ack(f.mid);
      const std::vector<std::uint8_t> wake = power_on(now);
      out.insert(out.end(), wake.begin(), wake.end());
      note("Reset: default configuration, WakeUp sent");
      return out;
    }
    case xbus::mid::wake_up_ack:
    case xbus::mtdata2_mid: return {};
    default:
      if (f.mid >= 0xE0) return {};  // bridge and vendor-private MIDs are not for the MTi
      return error(error_invalid_message, std::string("unsupported message ") +
                                              (xbus::mid_name(f.mid) != nullptr ? xbus::mid_name(f.mid) : "(unknown)"));
  }
}

std::vector<std::uint8_t> DeviceEmulator::set_output_configuration(std::span<const std::uint8_t> payload) {
  auto settings = xbus::decode_output_configuration(payload);
  if (!settings) return error(53, std::string(settings.error().what()));
  PlanError why;
  std::optional<OutputPlan> plan = OutputPlan::make(*settings, base_rate_hz_, why);
  if (!plan) return error(why.code, why.reason);
  plan_ = std::move(*plan);
  note("output configuration " + settings_text(plan_.settings()));
  return xbus::make_output_configuration(plan_.settings());
}

std::vector<std::uint8_t> DeviceEmulator::set_baudrate(std::span<const std::uint8_t> payload) {
  const std::optional<std::uint32_t> baud = xbus::baud_rate_of_code(payload[0]);
  if (payload.size() != 1 || !baud) return error(error_invalid_baud, "invalid baud rate code");
  baud_ = *baud;
  note("SetBaudrate: acked, the device talks at " + std::to_string(baud_) + " baud from now on");
  return xbus::make_ack(xbus::mid::set_baudrate);
}

std::vector<std::uint8_t> DeviceEmulator::go_to_measurement() {
  if (state_ == DeviceState::measurement) return xbus::make_ack(xbus::mid::go_to_measurement);
  const double need = plan_.bytes_per_second(base_rate_hz_);
  const double have = baud_ / 10.0;
  if (need > have) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the output needs %.0f bytes/s, %u baud carries %.0f", need,
                  static_cast<unsigned>(baud_), have);
    return error(error_data_overflow, buf);
  }
  state_ = DeviceState::measurement;
  note("GoToMeasurement: measurement state");
  return xbus::make_ack(xbus::mid::go_to_measurement);
}

}  // namespace rimu::sim
