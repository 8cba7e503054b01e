#include "config/daemon_config.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "config/json_reader.hpp"
#include "config/schema.hpp"
#include "core/units.hpp"
#include "drivers/hotplug/usb_id.hpp"
#include "drivers/net/cidr.hpp"
#include "drivers/net/host_port.hpp"

namespace rimu::config {
namespace {

using transport::TransportKind;

// ---- the descriptions: one per section, read and written by the same lines ----------

using schema::Names;
using schema::Unit;

const Names<TransportKind> transport_names = {
    {"serial", TransportKind::serial}, {"rfcomm", TransportKind::rfcomm}, {"tcp", TransportKind::tcp}};
const Names<ReedSource> reed_source_names = {
    {"bridge", ReedSource::bridge}, {"gpio", ReedSource::gpio}, {"modem", ReedSource::modem}};
const Names<IndexAcquisition> index_names = {{"start", IndexAcquisition::start}, {"wide", IndexAcquisition::wide}};
const Names<RmMode> mode_names = {{"paper", RmMode::paper}, {"increment", RmMode::increment}, {"continuous", RmMode::continuous}};
const Names<BiasMethod> bias_names = {{"harmonic", BiasMethod::harmonic}, {"mean", BiasMethod::mean}};
const Names<CouplingMethod> coupling_names = {
    {"joint", CouplingMethod::joint}, {"axis", CouplingMethod::axis}, {"none", CouplingMethod::none}};
const Names<xbus::InertialInput> inertial_names = {{"rates", xbus::InertialInput::rates},
                                                   {"increments", xbus::InertialInput::increments}};
const Names<Sampling> sampling_names = {{"point", Sampling::point}, {"mean", Sampling::mean}};
const Names<TiltedAxialAcc> tilted_names = {
    {"off", TiltedAxialAcc::off}, {"next_start", TiltedAxialAcc::next_start}, {"now", TiltedAxialAcc::now}};
const Names<xbus::DeltaVFrame> deltav_frame_names = {{"start", xbus::DeltaVFrame::start}, {"end", xbus::DeltaVFrame::end}};
const Names<reed::ModemLine> modem_line_names = {
    {"cts", reed::ModemLine::cts}, {"dsr", reed::ModemLine::dsr}, {"dcd", reed::ModemLine::dcd}, {"ri", reed::ModemLine::ri}};
const Names<std::string> level_names = {{"trace", "trace"}, {"debug", "debug"}, {"info", "info"},
                                        {"warn", "warn"},   {"error", "error"}};

// Units of the file that are not the struct's.
constexpr Unit milliseconds{[](double s) { return s * 1000.0; }, [](double ms) { return ms / 1000.0; }};
constexpr Unit deg_per_s{[](double rad) { return deg_from_rad(rad); }, [](double deg) { return rad_from_deg(deg); }};
constexpr Unit micro_g_unit{[](double m_s2) { return m_s2 / micro_g; }, [](double ug) { return ug * micro_g; }};
constexpr Unit milli_g_unit{[](double m_s2) { return m_s2 / (1000.0 * micro_g); }, [](double mg) { return mg * 1000.0 * micro_g; }};
constexpr Unit millimetre{[](double m) { return m * 1000.0; }, [](double mm) { return mm / 1000.0; }};
constexpr Unit deg_per_s_per_g{[](double rad_per_m_s2) { return deg_from_rad(rad_per_m_s2) * standard_gravity; },
                               [](double dps_per_g) { return rad_from_deg(dps_per_g) / standard_gravity; }};
constexpr Unit deg_per_h{[](double rad) { return deg_from_rad(rad) * 3600.0; },
                         [](double dph) { return rad_from_deg(dph / 3600.0); }};

// A line rate's only range: the MTi's baud table is one rule, in drivers/xbus (baud_code_of_rate).
constexpr std::uint32_t any_rate = std::numeric_limits<std::uint32_t>::max();

// Checks of a present value beyond its range (kept with their messages).
std::string not_empty(const std::string& s) { return s.empty() ? "must not be empty" : ""; }
std::string channel_1_30(const std::uint8_t& c) { return c < 1 ? "must be 1..30" : ""; }
std::string port_1_65535(const std::uint16_t& p) { return p < 1 ? "must be 1..65535" : ""; }
std::string points_1_2_4(const int& p) { return p == 3 ? "expected 1, 2 or 4, got 3" : ""; }
std::string at_least_one(const unsigned& n) { return n == 0 ? "expected 1 to 1024, got 0" : ""; }

template <class V, class Link>
void describe_link(V& v, Link& link) {  // transport::TransportOptions, the driver's struct
  v.choice("transport", link.kind, transport_names);
  v.object("serial", [&](auto& s) {
    s.text("path", link.serial.path, not_empty);
    s.count("baud", link.serial.baud, any_rate);  // which rates: transport::validate (the MTi's baud table)
    s.flag("exclusive", link.serial.exclusive);
    s.flag("low_latency", link.serial.low_latency);
    s.flag("rtscts", link.serial.rtscts);
  });
  v.object("rfcomm", [&](auto& s) {
    s.text("address", link.rfcomm.address);
    s.count("channel", link.rfcomm.channel, std::uint8_t{30}, channel_1_30);
    s.millis("connect_timeout_ms", link.rfcomm.connect_timeout, NumberRange::closed(100, 120000));
  });
  v.object("tcp", [&](auto& s) {
    s.text("host", link.tcp.host, not_empty);
    s.count("port", link.tcp.port, std::uint16_t{65535}, port_1_65535);
    s.millis("connect_timeout_ms", link.tcp.connect_timeout, NumberRange::closed(100, 120000));
  });
}

template <class V, class Device>
void describe_device(V& v, Device& d) {  // DeviceOptions
  describe_link(v, d.link);
  v.flag("configure", d.session.configure);  // session::SessionOptions, the driver's struct
  v.number("output_rate_hz", d.output_rate_hz, NumberRange::closed(1, 400));
  v.flag("high_rate", d.high_rate);
  v.number("high_rate_hz", d.high_rate_hz, NumberRange::closed(1, 1000));
  v.choice("inertial", d.inertial, inertial_names);
  v.count("set_baud", d.session.set_baud, any_rate);  // which rates: session::validate
  v.seconds("step_timeout_s", d.session.step_timeout, NumberRange::closed(0.05, 60));
  v.tries("step_retries", d.session.step_tries, 100);
  v.bound("retries", d.backoff.max_retries, 1000000u);  // transport::BackoffOptions, the driver's struct
  v.seconds("backoff_initial_s", d.backoff.initial, NumberRange::closed(0.01, 600));
  v.seconds("backoff_max_s", d.backoff.max, NumberRange::closed(0.01, 3600));
  v.flag("usb_hotplug", d.usb_hotplug);
  v.text("usb_id", d.usb_id);
}

/// `reed`: where the edges come from (ReedSourceOptions) and what the RM core reads of them.
template <class V, class Reed, class Rm>
void describe_reed(V& v, Reed& s, Rm& rm) {
  v.choice("source", s.source, reed_source_names);
  v.integer("magnets", rm.magnets, 2, 16);
  v.choice("index", rm.index, index_names);
  v.count("bridge_mid", s.bridge_mid, std::uint8_t{255});
  v.scaled("debounce_ms", rm.debounce_s, NumberRange::closed(0, 100), milliseconds);
  v.number("stall_factor", rm.stall_factor, NumberRange::closed(1.1, 100));
  v.number("index_tolerance", rm.index_tolerance, NumberRange::closed(0.01, 0.45));
  v.number("wide_ratio", rm.wide_ratio, NumberRange::closed(1.1, 10));
  v.object("gpio", [&](auto& g) {  // reed::GpioOptions
    g.text("chip", s.gpio.chip, not_empty);
    g.count("line", s.gpio.line, 1023u);
    g.flag("active_low", s.gpio.active_low);
    g.count("debounce_us", s.gpio.debounce_us, 1000000u);
  });
  v.object("modem", [&](auto& m) {  // reed::ModemOptions
    m.text("path", s.modem.path, not_empty);
    m.word("line", s.modem.line, modem_line_names);
    m.flag("active_low", s.modem.invert);
  });
}

template <class V, class Rm>
void describe_rm(V& v, Rm& rm) {  // RmOptions, the `rm` section
  v.choice("mode", rm.mode, mode_names);
  v.integer("points", rm.points, 1, 4, points_1_2_4);
  v.choice("bias", rm.bias, bias_names);
  v.flag("axial_calibration", rm.axial_calibration);
  v.flag("magnet_calibration", rm.magnet_calibration);
  v.choice("coupling", rm.coupling, coupling_names);
  v.integer("coupling_revs", rm.coupling_revs, 1, 100000);
  v.integer("coupling_lock_revs", rm.coupling_lock_revs, 1, 100000);
  v.integer("bias_revs", rm.bias_revs, 1, 100000);
  v.flag("axial_zupt", rm.axial_zupt);
  v.flag("axial_acc", rm.axial_acc);  // the axial accelerometer against normal gravity (site)
  v.number("axial_acc_max_tilt_deg", rm.axial_acc_max_tilt_deg, NumberRange::closed(0, 80));
  v.choice("axial_acc_tilted", rm.axial_acc_tilted, tilted_names);  // … beyond it, from standstills' tilts
  v.flag("in_plane_scale", rm.in_plane_scale);  // the in-plane accelerometers' common scale (site, horizontal axis)
  v.number("in_plane_scale_max_elevation_deg", rm.in_plane_scale_max_elevation_deg, NumberRange::closed(0, 10));
  v.flag("g_sensitivity", rm.g_sensitivity);  // the in-plane gyros' unmodulated g-sensitivity (site)
  v.flag("ripple_phase", rm.ripple_phase);
  v.number("axial_zupt_window_s", rm.axial_zupt_window_s, NumberRange::closed(1, 3600));
  v.number("standstill_revs", rm.standstill_revs, NumberRange::closed(0.25, 100));
  v.number("passthrough_period_s", rm.passthrough_period_s, NumberRange::closed(0.001, 60));
  v.number("axial_bias_window_s", rm.axial_bias_window_s, NumberRange::closed(0.1, 3600));
  v.number("axial_bias_margin_s", rm.axial_bias_margin_s, NumberRange::closed(0, 5));
  v.integer("axial_scale_revs", rm.axial_scale_revs, 1, 1000);
  v.number("max_sample_rate_hz", rm.max_sample_rate_hz, NumberRange::closed(1, 10000));
  v.number("max_rev_period_s", rm.max_rev_period_s, NumberRange::closed(0.01, 100));
}

template <class V, class Publish>
void describe_publish(V& v, Publish& p) {  // PublishOptions
  v.text("control", p.control);
  v.strings("allow", p.allow);
  v.count("max_subscribers", p.max_subscribers, 1024u);
  v.strings("destinations", p.destinations);
  v.words("destination_streams", p.destination_streams, stream_names);
  v.number("status_period_s", p.status_period_s, NumberRange::closed(0.05, 3600));
  v.number("error_rate_per_s", p.error_rate_per_s, NumberRange::closed(0, 10000));
  v.count("max_leases_per_host", p.max_leases_per_host, 1024u, at_least_one);
  v.number("host_request_rate_per_s", p.host_request_rate_per_s, NumberRange::closed(1, 100000));
  v.count("multicast_ttl", p.multicast_ttl, 255u);
  v.text("metrics", p.metrics);
}

/// The whole file, section by section (in the order errors are found).
template <class V, class Config>
void describe_config(V& v, Config& c) {  // DaemonConfig
  v.object("device", [&](auto& s) { describe_device(s, c.device); });
  v.object("reed", [&](auto& s) { describe_reed(s, c.reed, c.rm); });
  v.object("bridge", [&](auto& s) {
    s.number("frame_delay_us", c.stream.frame_delay_us, NumberRange::closed(-1e6, 1e6));
  });
  v.object("rm", [&](auto& s) { describe_rm(s, c.rm); });
  v.object("site", [&](auto& s) {
    s.optional_number("latitude_deg", c.rm.latitude_deg, NumberRange::closed(-90, 90));
    s.number("height_m", c.rm.height_m, NumberRange::closed(-1000, 20000));  // normal gravity's free-air term
    s.optional_number("axis_azimuth_deg", c.rm.axis_azimuth_deg, NumberRange::closed(-360, 360));
    // The accelerometers' offset from the axis in the sensor frame (RmOptions::lever_arm_m).
    s.object("lever_arm_mm", [&](auto& l) {
      l.scaled("x", c.rm.lever_arm_m.x(), NumberRange::closed(-1000, 1000), millimetre);
      l.scaled("y", c.rm.lever_arm_m.y(), NumberRange::closed(-1000, 1000), millimetre);
    });
  });
  v.object("sensor", [&](auto& s) {  // the same keys as rimu-sim's sensor section (datasheet units)
    // What a sample is (docs/method-implementation.md "What a sample is"): the core
    // de-rotates a mean at its interval's mid-angle, an HR value at t − hr_delay_s; DeltaV
    // is turned from its frame into the interval's mid frame.
    s.choice("sampling", c.rm.sampling, sampling_names);
    s.number("hr_delay_s", c.rm.hr_delay_s, NumberRange::closed(0, 0.1));
    s.choice("deltav_frame", c.stream.deltav_frame, deltav_frame_names);
    s.object("gyro", [&](auto& g) {
      g.scaled("noise_density_dps_rthz", c.rm.gyro_noise_density, NumberRange::closed(1e-6, 10), deg_per_s);
      // The bias model of the increments' variances (docs/consumers.md "Variances").
      g.scaled("bias_instability_dph", c.rm.gyro_bias_instability, NumberRange::closed(0, 1e5), deg_per_h);
      g.number("bias_corr_time_s", c.rm.gyro_bias_corr_time_s, NumberRange::closed(0.001, 1e7));
      g.scaled("turn_on_bias_spread_dps", c.rm.gyro_bias_spread, NumberRange::closed(0, 500), deg_per_s);
      // The g-sensitivity estimate's prior (GyroGSensitivity): 1σ of each element of G.
      g.scaled("g_sensitivity_spread_dps_per_g", c.rm.gyro_g_sensitivity_spread, NumberRange::closed(1e-6, 1),
               deg_per_s_per_g);
    });
    s.object("acc", [&](auto& a) {
      a.scaled("noise_density_ug_rthz", c.rm.acc_noise_density, NumberRange::closed(0.01, 1e6), micro_g_unit);
      a.scaled("bias_instability_mg", c.rm.acc_bias_instability, NumberRange::closed(0, 1000), milli_g_unit);
      a.number("bias_corr_time_s", c.rm.acc_bias_corr_time_s, NumberRange::closed(0.001, 1e7));
      a.scaled("turn_on_bias_spread_mg", c.rm.acc_bias_spread, NumberRange::closed(0, 1e4), milli_g_unit);
    });
  });
  v.object("state", [&](auto& s) { s.optional_text("directory", c.state.directory); });
  v.object("publish", [&](auto& s) { describe_publish(s, c.publish); });
  v.object("record", [&](auto& s) {
    s.text("directory", c.record.directory);
    s.number("rotate_mb", c.record.rotate_mb, NumberRange::closed(0.01, 1e6));
    s.count("max_files", c.record.max_files, 1000000u);
  });
  v.object("log", [&](auto& s) {
    s.choice("level", c.log.level, level_names);
    s.flag("journald", c.log.journald);
  });
  v.object("realtime", [&](auto& s) {
    s.integer("priority", c.realtime.priority, 0, 99);
    s.integers("cpus", c.realtime.cpus, 1024, NumberRange::closed(0, 1023));
    s.flag("mlockall", c.realtime.mlockall);
  });
}

}  // namespace

std::string config_pointer(const DaemonConfig& c, const Error& e, std::string_view section) {
  schema::Locator locator(e.member);
  if (e.member != nullptr) describe_config(locator, c);
  if (!locator.found()) return std::string(section) + e.pointer;  // no key holds it: its path
  return *locator.found();
}

void apply_device_to_stream(DaemonConfig& c) {
  c.stream.inertial = c.device.inertial;
  c.stream.nominal_interval_s = 1.0 / c.device.output_rate_hz;
}

namespace {

/// The file's sections into `c` over its values: types, ranges and unknown keys (the
/// schema's checks); throws ConfigError naming the key.
void read_sections(const nlohmann::json& doc, DaemonConfig& c) {
  ObjectReader top(doc, "");
  schema::Reader r(top);
  describe_config(r, c);
  c.stream.bridge_mid = c.reed.bridge_mid;  // the decoder reads the bridge's edge messages
  top.finish();
  apply_device_to_stream(c);
}

/// The rules the schema cannot hold: each section's validate() (across fields, and what a
/// value means beyond its range: addresses, the MTi's baud table).
void validate_sections(const DaemonConfig& c) {
  const auto check = [&](std::string_view section, const Expected<void>& ok) {
    if (!ok) throw ConfigError(config_pointer(c, ok.error(), section), ok.error().message);
  };
  check("/device", c.device.validate());
  check("/publish", c.publish.validate());
  check("/rm", c.rm.validate());
}

}  // namespace

void validate_daemon_config(const DaemonConfig& c) {
  // The ranges are the schema's alone: a config made in code is checked by reading it back
  // as the file that would hold it (the key named, in the file's units).
  DaemonConfig as_read;
  read_sections(daemon_config_to_json(c), as_read);
  validate_sections(c);
}

Expected<void> DeviceOptions::validate() const {
  // In the file's words: the driver's own check (below) names its members.
  if (backoff.max < backoff.initial) return Error::at(&backoff.max, "/backoff/max", "must not be below backoff_initial_s");
  if (auto ok = transport::validate(link); !ok) return ok.error().within("link");
  if (inertial == xbus::InertialInput::increments && high_rate)
    return Error::at(&inertial, "/inertial",
                     "\"increments\" (DeltaQ/DeltaV at output_rate_hz) cannot be combined with high_rate: true "
                     "(AccelerationHR/RateOfTurnHR); set high_rate to false or inertial to \"rates\"");
  if (session.configure) {
    const double& rate = high_rate ? high_rate_hz : output_rate_hz;
    if (const Expected<void> ok = session::validate_rate(rate); !ok)
      return Error::at(&rate, high_rate ? "/high_rate_hz" : "/output_rate_hz", ok.error().message);
  }
  if (auto ok = session::validate(session); !ok) return ok.error().within("session");
  if (auto ok = transport::validate(backoff); !ok) return ok.error().within("backoff");
  // Malformed, it is an error even with usb_hotplug off: a start would warn and watch nothing.
  if (const auto id = hotplug::parse_usb_id(usb_id); !id) return Error::at(&usb_id, "/usb_id", id.error().message);
  return {};
}

Expected<void> PublishOptions::validate() const {
  if (control.empty()) return Error::at(&control, "/control", "must be HOST:PORT");
  if (const Expected<void> ok = net::check_host_port(control); !ok) return Error::at(&control, "/control", ok.error().message);
  for (std::size_t i = 0; i < allow.size(); ++i)
    if (const Expected<net::Cidr> c = net::Cidr::read(allow[i]); !c)
      return Error::at(&allow[i], "/allow/" + std::to_string(i), c.error().message);
  for (std::size_t i = 0; i < destinations.size(); ++i)
    if (const Expected<void> ok = net::check_host_port(destinations[i]); !ok)
      return Error::at(&destinations[i], "/destinations/" + std::to_string(i), ok.error().message);
  if (!metrics.empty())
    if (const Expected<void> ok = net::check_host_port(metrics); !ok) return Error::at(&metrics, "/metrics", ok.error().message);
  return {};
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
  read_sections(doc, c);
  // What a start checks beyond the types and ranges, but without the world: the same
  // functions the start runs (DeviceLink, PublishSettings), so --check-config says it too.
  validate_sections(c);
  return c;
}

DaemonConfig load_daemon_config_file(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw ConfigError("", "cannot read " + path, ErrorKind::unreadable);
  return load_daemon_config(parse_json_with_comments(*text, path));
}

nlohmann::json daemon_config_to_json(const DaemonConfig& c) {
  nlohmann::json j = nlohmann::json::object();
  schema::Writer w(j);
  describe_config(w, c);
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
                                                "/publish/max_leases_per_host", "/publish/host_request_rate_per_s",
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
