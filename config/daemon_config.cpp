#include "config/daemon_config.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "config/json_reader.hpp"
#include "drivers/net/cidr.hpp"
#include "drivers/net/host_port.hpp"

namespace rimu::config {
namespace {

using transport::TransportKind;

/// Where each RmOptions field lives in the file (RmOptions::validate names the field).
std::string rm_field_pointer(const std::string& field) {
  static const std::map<std::string, std::string> where = {
      {"magnets", "/reed/magnets"},           {"index", "/reed/index"},
      {"debounce_s", "/reed/debounce_ms"},    {"stall_factor", "/reed/stall_factor"},
      {"index_tolerance", "/reed/index_tolerance"}, {"wide_ratio", "/reed/wide_ratio"},
      {"latitude_deg", "/site/latitude_deg"}, {"axis_azimuth_deg", "/site/axis_azimuth_deg"},
      {"gyro_noise_density", "/sensor/gyro/noise_density_dps_rthz"},
      {"acc_noise_density", "/sensor/acc/noise_density_ug_rthz"}};
  const auto it = where.find(field);
  return it != where.end() ? it->second : "/rm/" + field;
}

double ms_to_s(double ms) { return ms / 1000.0; }

void read_device(ObjectReader& r, DeviceOptions& d) {
  r.read_enum("transport", d.link.kind,
              {{"serial", TransportKind::serial}, {"rfcomm", TransportKind::rfcomm}, {"tcp", TransportKind::tcp}});
  r.read_object("serial", [&](ObjectReader& s) {
    s.read("path", d.link.serial.path);
    s.read_unsigned("baud", d.link.serial.baud, 4000000u);
    s.read("exclusive", d.link.serial.exclusive);
    s.read("low_latency", d.link.serial.low_latency);
    s.read("rtscts", d.link.serial.rtscts);
    if (d.link.serial.path.empty()) throw ConfigError(s.pointer_of("path"), "must not be empty");
    if (d.link.serial.baud < 1200) throw ConfigError(s.pointer_of("baud"), "must be at least 1200");
  });
  r.read_object("rfcomm", [&](ObjectReader& s) {
    s.read("address", d.link.rfcomm.address);
    unsigned ch = d.link.rfcomm.channel;
    s.read_unsigned("channel", ch, 30u);
    if (ch < 1) throw ConfigError(s.pointer_of("channel"), "must be 1..30");
    d.link.rfcomm.channel = static_cast<std::uint8_t>(ch);
    double t = static_cast<double>(d.link.rfcomm.connect_timeout.count());
    s.read_number("connect_timeout_ms", t, NumberRange::closed(100, 120000));
    d.link.rfcomm.connect_timeout = std::chrono::milliseconds(static_cast<long>(t));
  });
  r.read_object("tcp", [&](ObjectReader& s) {
    s.read("host", d.link.tcp.host);
    unsigned port = d.link.tcp.port;
    s.read_unsigned("port", port, 65535u);
    if (port < 1) throw ConfigError(s.pointer_of("port"), "must be 1..65535");
    d.link.tcp.port = static_cast<std::uint16_t>(port);
    double t = static_cast<double>(d.link.tcp.connect_timeout.count());
    s.read_number("connect_timeout_ms", t, NumberRange::closed(100, 120000));
    d.link.tcp.connect_timeout = std::chrono::milliseconds(static_cast<long>(t));
    if (d.link.tcp.host.empty()) throw ConfigError(s.pointer_of("host"), "must not be empty");
  });
  r.read("configure", d.configure);
  r.read_number("output_rate_hz", d.output_rate_hz, NumberRange::closed(1, 400));
  r.read("high_rate", d.high_rate);
  r.read_number("high_rate_hz", d.high_rate_hz, NumberRange::closed(1, 1000));
  r.read_unsigned("set_baud", d.set_baud, 4000000u);
  r.read_number("step_timeout_s", d.step_timeout_s, NumberRange::closed(0.05, 60));
  r.read_integer("step_retries", d.step_retries, 0, 100);
  r.read_integer("retries", d.retries, 0, 1000000);
  r.read_number("backoff_initial_s", d.backoff_initial_s, NumberRange::closed(0.01, 600));
  r.read_number("backoff_max_s", d.backoff_max_s, NumberRange::closed(0.01, 3600));
  r.read("usb_hotplug", d.usb_hotplug);
  r.read("usb_id", d.usb_id);
}

void read_reed(ObjectReader& r, ReedSourceOptions& s, RmOptions& rm, xbus::StreamDecoderOptions& stream) {
  r.read_enum("source", s.source, {{"bridge", ReedSource::bridge}, {"gpio", ReedSource::gpio}, {"modem", ReedSource::modem}});
  r.read_integer("magnets", rm.magnets, 2, 16);
  r.read_enum("index", rm.index, {{"start", IndexAcquisition::start}, {"wide", IndexAcquisition::wide}});
  unsigned mid = s.bridge_mid;
  r.read_unsigned("bridge_mid", mid, 255u);
  s.bridge_mid = static_cast<std::uint8_t>(mid);
  stream.bridge_mid = s.bridge_mid;
  double debounce_ms = rm.debounce_s * 1000.0;
  r.read_number("debounce_ms", debounce_ms, NumberRange::closed(0, 100));
  rm.debounce_s = ms_to_s(debounce_ms);
  r.read_number("stall_factor", rm.stall_factor, NumberRange::closed(1.1, 100));
  r.read_number("index_tolerance", rm.index_tolerance, NumberRange::closed(0.01, 0.45));
  r.read_number("wide_ratio", rm.wide_ratio, NumberRange::closed(1.1, 10));
  r.read_object("gpio", [&](ObjectReader& g) {
    g.read("chip", s.gpio_chip);
    g.read_unsigned("line", s.gpio_line, 1023u);
    g.read("active_low", s.gpio_active_low);
    g.read_unsigned("debounce_us", s.gpio_debounce_us, 1000000u);
    if (s.gpio_chip.empty()) throw ConfigError(g.pointer_of("chip"), "must not be empty");
  });
  r.read_object("modem", [&](ObjectReader& m) {
    m.read("path", s.modem_path);
    const nlohmann::json* line = m.get("line");
    if (line) {
      std::string v;
      m.read("line", v);
      if (v != "cts" && v != "dsr" && v != "dcd" && v != "ri")
        throw ConfigError(m.pointer_of("line"), "expected one of cts, dsr, dcd, ri, got " + describe(*line));
      s.modem_line = v;
    }
    m.read("active_low", s.modem_active_low);
    if (s.modem_path.empty()) throw ConfigError(m.pointer_of("path"), "must not be empty");
  });
}

void read_rm(ObjectReader& r, RmOptions& rm) {
  r.read_enum("mode", rm.mode, {{"paper", RmMode::paper}, {"increment", RmMode::increment}, {"continuous", RmMode::continuous}});
  const nlohmann::json* p = r.get("points");
  if (p) {
    r.read_integer("points", rm.points, 1, 4);
    if (rm.points == 3) throw ConfigError(r.pointer_of("points"), "expected 1, 2 or 4, got 3");
  }
  r.read_enum("bias", rm.bias, {{"harmonic", BiasMethod::harmonic}, {"mean", BiasMethod::mean}});
  r.read("axial_calibration", rm.axial_calibration);
  r.read("magnet_calibration", rm.magnet_calibration);
  r.read_enum("coupling", rm.coupling, {{"joint", CouplingMethod::joint}, {"axis", CouplingMethod::axis}, {"none", CouplingMethod::none}});
  r.read_integer("coupling_revs", rm.coupling_revs, 1, 100000);
  r.read_integer("coupling_lock_revs", rm.coupling_lock_revs, 1, 100000);
  r.read_integer("bias_revs", rm.bias_revs, 1, 100000);
  r.read("axial_zupt", rm.axial_zupt);
  r.read("ripple_phase", rm.ripple_phase);
  r.read_number("axial_zupt_window_s", rm.axial_zupt_window_s, NumberRange::closed(1, 3600));
  r.read_number("standstill_revs", rm.standstill_revs, NumberRange::closed(0.25, 100));
  r.read_number("passthrough_period_s", rm.passthrough_period_s, NumberRange::closed(0.001, 60));
  r.read_number("axial_bias_window_s", rm.axial_bias_window_s, NumberRange::closed(0.1, 3600));
  r.read_number("axial_bias_margin_s", rm.axial_bias_margin_s, NumberRange::closed(0, 5));
  r.read_integer("axial_scale_revs", rm.axial_scale_revs, 1, 1000);
  r.read_number("max_sample_rate_hz", rm.max_sample_rate_hz, NumberRange::closed(1, 10000));
  r.read_number("max_rev_period_s", rm.max_rev_period_s, NumberRange::closed(0.01, 100));
}

void read_publish(ObjectReader& r, PublishOptions& p) {
  r.read("control", p.control);
  r.read_strings("allow", p.allow);
  r.read_unsigned("max_subscribers", p.max_subscribers, 1024u);
  r.read_strings("destinations", p.destinations);
  if (const nlohmann::json* v = r.get("destination_streams")) {
    r.read_strings("destination_streams", p.destination_streams);
    for (std::size_t i = 0; i < p.destination_streams.size(); ++i) {
      const std::string& s = p.destination_streams[i];
      if (s != "imu" && s != "status" && s != "event")
        throw ConfigError(pointer_append(r.pointer_of("destination_streams"), std::to_string(i)),
                          "expected one of imu, status, event, got " + describe((*v)[i]));
    }
  }
  r.read_number("status_period_s", p.status_period_s, NumberRange::closed(0.05, 3600));
  r.read_number("error_rate_per_s", p.error_rate_per_s, NumberRange::closed(0, 10000));
  r.read_unsigned("multicast_ttl", p.multicast_ttl, 255u);
}

/// A section's validate() result ("<field>: <reason>", the field a path below the
/// section) as the ConfigError a loader throws.
void throw_if_bad(const std::string& section, const std::optional<std::string>& bad) {
  if (!bad) return;
  const std::size_t colon = bad->find(':');
  if (colon == std::string::npos) throw ConfigError(section, *bad);
  const std::size_t reason = bad->find_first_not_of(' ', colon + 1);
  throw ConfigError(section + "/" + bad->substr(0, colon), reason == std::string::npos ? "" : bad->substr(reason));
}

}  // namespace

std::optional<std::string> DeviceOptions::validate() const {
  if (backoff_max_s < backoff_initial_s) return "backoff_max_s: must not be below backoff_initial_s";
  std::string bad = transport::validate(link);  // "serial.baud: …"
  if (!bad.empty()) {
    const std::size_t colon = bad.find(':');
    for (std::size_t i = 0; i < colon && i < bad.size(); ++i)
      if (bad[i] == '.') bad[i] = '/';
    return bad;
  }
  if (configure) {
    const std::string bad_rate = session::validate_rate(high_rate ? high_rate_hz : output_rate_hz);
    if (!bad_rate.empty()) return std::string(high_rate ? "high_rate_hz: " : "output_rate_hz: ") + bad_rate;
  }
  bad = session::validate(session_options());
  if (!bad.empty()) return bad;
  return std::nullopt;
}

session::SessionOptions DeviceOptions::session_options() const {
  session::SessionOptions s;
  s.configure = configure;
  if (configure && session::validate_rate(high_rate ? high_rate_hz : output_rate_hz).empty())
    s.output = session::output_settings(output_rate_hz, high_rate, high_rate_hz);
  s.line_baud = link.kind == transport::TransportKind::serial ? link.serial.baud : 0;
  s.set_baud = set_baud;
  s.step_timeout = std::chrono::milliseconds(std::llround(step_timeout_s * 1000.0));
  s.step_tries = std::max(1, step_retries);
  return s;
}

std::optional<std::string> PublishOptions::validate() const {
  if (control.empty()) return "control: must be HOST:PORT";
  if (const std::string bad = net::validate_host_port(control); !bad.empty()) return "control: " + bad;
  for (std::size_t i = 0; i < allow.size(); ++i) {
    try {
      (void)net::Cidr::parse(allow[i]);
    } catch (const std::invalid_argument& e) {
      return "allow/" + std::to_string(i) + ": " + e.what();
    }
  }
  for (std::size_t i = 0; i < destinations.size(); ++i)
    if (const std::string bad = net::validate_host_port(destinations[i]); !bad.empty())
      return "destinations/" + std::to_string(i) + ": " + bad;
  for (std::size_t i = 0; i < destination_streams.size(); ++i) {
    const std::string& s = destination_streams[i];
    if (s != "imu" && s != "status" && s != "event")
      return "destination_streams/" + std::to_string(i) + ": expected one of imu, status, event, got " +
             describe(nlohmann::json(s));
  }
  return std::nullopt;
}

const char* to_string(ReedSource s) {
  switch (s) {
    case ReedSource::bridge: return "bridge";
    case ReedSource::gpio: return "gpio";
    case ReedSource::modem: return "modem";
  }
  return "bridge";
}

DaemonConfig load_daemon_config(const nlohmann::json& doc) {
  DaemonConfig c;
  ObjectReader top(doc, "");
  top.read_object("device", [&](ObjectReader& r) { read_device(r, c.device); });
  top.read_object("reed", [&](ObjectReader& r) { read_reed(r, c.reed, c.rm, c.stream); });
  top.read_object("bridge", [&](ObjectReader& r) {
    r.read_number("frame_delay_us", c.stream.frame_delay_us, NumberRange::closed(-1e6, 1e6));
  });
  top.read_object("rm", [&](ObjectReader& r) { read_rm(r, c.rm); });
  top.read_object("site", [&](ObjectReader& r) {
    if (r.has("latitude_deg")) {
      double lat = 0;
      r.read_number("latitude_deg", lat, NumberRange::closed(-90, 90));
      c.rm.latitude_deg = lat;
    }
    if (r.has("axis_azimuth_deg")) {
      double az = 0;
      r.read_number("axis_azimuth_deg", az, NumberRange::closed(-360, 360));
      c.rm.axis_azimuth_deg = az;
    }
  });
  top.read_object("sensor", [&](ObjectReader& r) {
    // The same keys as rimu-sim's sensor section (datasheet units).
    r.read_object("gyro", [&](ObjectReader& g) {
      double n = c.rm.gyro_noise_density * 180.0 / std::numbers::pi;
      g.read_number("noise_density_dps_rthz", n, NumberRange::closed(1e-6, 10));
      c.rm.gyro_noise_density = n * std::numbers::pi / 180.0;
    });
    r.read_object("acc", [&](ObjectReader& a) {
      double n = c.rm.acc_noise_density / 9.80665e-6;
      a.read_number("noise_density_ug_rthz", n, NumberRange::closed(0.01, 1e6));
      c.rm.acc_noise_density = n * 9.80665e-6;
    });
  });
  top.read_object("state", [&](ObjectReader& r) {
    if (r.has("directory")) {
      std::string d;
      r.read("directory", d);
      c.state.directory = d;
    }
  });
  top.read_object("publish", [&](ObjectReader& r) { read_publish(r, c.publish); });
  top.read_object("record", [&](ObjectReader& r) {
    r.read("directory", c.record.directory);
    r.read_number("rotate_mb", c.record.rotate_mb, NumberRange::closed(0.01, 1e6));
    r.read_unsigned("max_files", c.record.max_files, 1000000u);
  });
  top.read_object("log", [&](ObjectReader& r) {
    r.read_enum("level", c.log.level, {{"trace", std::string("trace")}, {"debug", std::string("debug")},
                                        {"info", std::string("info")}, {"warn", std::string("warn")},
                                        {"error", std::string("error")}});
    r.read("journald", c.log.journald);
  });
  top.read_object("realtime", [&](ObjectReader& r) {
    r.read_integer("priority", c.realtime.priority, 0, 99);
    if (const nlohmann::json* v = r.get("cpus")) {
      std::vector<double> cpus;
      r.read_numbers("cpus", cpus, 0, 1024, NumberRange::closed(0, 1023));
      c.realtime.cpus.clear();
      for (std::size_t i = 0; i < cpus.size(); ++i) {
        if (cpus[i] != std::floor(cpus[i]))
          throw ConfigError(pointer_append(r.pointer_of("cpus"), std::to_string(i)),
                            "expected unsigned integer, got " + describe((*v)[i]));
        c.realtime.cpus.push_back(static_cast<int>(cpus[i]));
      }
    }
    r.read("mlockall", c.realtime.mlockall);
  });
  top.finish();
  // What a start checks beyond the types and ranges, but without the world: the same
  // functions the start runs (DeviceLink, PublishSettings), so --check-config says it too.
  throw_if_bad("/device", c.device.validate());
  throw_if_bad("/publish", c.publish.validate());
  if (auto bad = c.rm.validate()) {
    const std::size_t colon = bad->find(':');
    const std::string field = bad->substr(0, colon);
    throw ConfigError(rm_field_pointer(field), colon == std::string::npos ? *bad : bad->substr(colon + 2));
  }
  return c;
}

DaemonConfig load_daemon_config_file(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw ConfigError("", "cannot read " + path);
  return load_daemon_config(parse_json_with_comments(*text, path));
}

nlohmann::json daemon_config_to_json(const DaemonConfig& c) {
  const DeviceOptions& d = c.device;
  nlohmann::json j;
  j["device"] = {
      {"transport", transport::to_string(d.link.kind)},
      {"serial", {{"path", d.link.serial.path}, {"baud", d.link.serial.baud}, {"exclusive", d.link.serial.exclusive},
                  {"low_latency", d.link.serial.low_latency}, {"rtscts", d.link.serial.rtscts}}},
      {"rfcomm", {{"address", d.link.rfcomm.address}, {"channel", d.link.rfcomm.channel},
                  {"connect_timeout_ms", d.link.rfcomm.connect_timeout.count()}}},
      {"tcp", {{"host", d.link.tcp.host}, {"port", d.link.tcp.port}, {"connect_timeout_ms", d.link.tcp.connect_timeout.count()}}},
      {"configure", d.configure}, {"output_rate_hz", d.output_rate_hz}, {"high_rate", d.high_rate},
      {"high_rate_hz", d.high_rate_hz}, {"set_baud", d.set_baud}, {"step_timeout_s", d.step_timeout_s},
      {"step_retries", d.step_retries}, {"retries", d.retries}, {"backoff_initial_s", d.backoff_initial_s},
      {"backoff_max_s", d.backoff_max_s}, {"usb_hotplug", d.usb_hotplug}, {"usb_id", d.usb_id}};
  const ReedSourceOptions& s = c.reed;
  j["reed"] = {{"source", to_string(s.source)}, {"magnets", c.rm.magnets}, {"index", to_string(c.rm.index)},
               {"bridge_mid", s.bridge_mid}, {"debounce_ms", c.rm.debounce_s * 1000.0},
               {"stall_factor", c.rm.stall_factor}, {"index_tolerance", c.rm.index_tolerance},
               {"wide_ratio", c.rm.wide_ratio},
               {"gpio", {{"chip", s.gpio_chip}, {"line", s.gpio_line}, {"active_low", s.gpio_active_low},
                         {"debounce_us", s.gpio_debounce_us}}},
               {"modem", {{"path", s.modem_path}, {"line", s.modem_line}, {"active_low", s.modem_active_low}}}};
  j["bridge"] = {{"frame_delay_us", c.stream.frame_delay_us}};
  j["rm"] = {{"mode", to_string(c.rm.mode)}, {"points", c.rm.points}, {"bias", to_string(c.rm.bias)},
             {"axial_calibration", c.rm.axial_calibration}, {"magnet_calibration", c.rm.magnet_calibration},
             {"coupling", to_string(c.rm.coupling)}, {"coupling_revs", c.rm.coupling_revs},
             {"coupling_lock_revs", c.rm.coupling_lock_revs}, {"bias_revs", c.rm.bias_revs},
             {"axial_zupt", c.rm.axial_zupt}, {"ripple_phase", c.rm.ripple_phase}, {"axial_zupt_window_s", c.rm.axial_zupt_window_s},
             {"standstill_revs", c.rm.standstill_revs}, {"passthrough_period_s", c.rm.passthrough_period_s},
             {"axial_bias_window_s", c.rm.axial_bias_window_s}, {"axial_bias_margin_s", c.rm.axial_bias_margin_s},
             {"axial_scale_revs", c.rm.axial_scale_revs},
             {"max_sample_rate_hz", c.rm.max_sample_rate_hz}, {"max_rev_period_s", c.rm.max_rev_period_s}};
  j["site"] = nlohmann::json::object();
  if (c.rm.latitude_deg) j["site"]["latitude_deg"] = *c.rm.latitude_deg;
  if (c.rm.axis_azimuth_deg) j["site"]["axis_azimuth_deg"] = *c.rm.axis_azimuth_deg;
  const PublishOptions& p = c.publish;
  j["publish"] = {{"control", p.control}, {"allow", p.allow}, {"max_subscribers", p.max_subscribers},
                  {"destinations", p.destinations}, {"destination_streams", p.destination_streams},
                  {"status_period_s", p.status_period_s}, {"error_rate_per_s", p.error_rate_per_s},
                  {"multicast_ttl", p.multicast_ttl}};
  j["record"] = {{"directory", c.record.directory}, {"rotate_mb", c.record.rotate_mb}, {"max_files", c.record.max_files}};
  j["log"] = {{"level", c.log.level}, {"journald", c.log.journald}};
  j["realtime"] = {{"priority", c.realtime.priority}, {"cpus", c.realtime.cpus}, {"mlockall", c.realtime.mlockall}};
  j["sensor"] = {{"gyro", {{"noise_density_dps_rthz", c.rm.gyro_noise_density * 180.0 / std::numbers::pi}}},
                 {"acc", {{"noise_density_ug_rthz", c.rm.acc_noise_density / 9.80665e-6}}}};
  j["state"] = nlohmann::json::object();
  if (c.state.directory) j["state"]["directory"] = *c.state.directory;
  return j;
}

std::vector<std::string> restart_required_changes(const DaemonConfig& running, const DaemonConfig& next) {
  const nlohmann::json a = daemon_config_to_json(running), b = daemon_config_to_json(next);
  std::vector<std::string> changed;
  // Everything but the publish destinations/allow-list/status period and the log level
  // shapes threads, sockets or the core's state: those need a restart.
  static const std::vector<std::string> live = {"/publish/allow", "/publish/destinations",
                                                "/publish/destination_streams", "/publish/status_period_s",
                                                "/publish/max_subscribers", "/publish/error_rate_per_s",
                                                "/log/level"};
  const nlohmann::json diff = nlohmann::json::diff(a, b);
  for (const nlohmann::json& op : diff) {
    const std::string path = op.value("path", "");
    bool ok = false;
    for (const std::string& l : live)
      if (path.rfind(l, 0) == 0) ok = true;
    if (!ok) changed.push_back(path);
  }
  return changed;
}

}  // namespace rimu::config
