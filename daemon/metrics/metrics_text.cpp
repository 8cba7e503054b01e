#include "daemon/metrics/metrics_text.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <iterator>
#include <numbers>
#include <utility>
#include <vector>

#include "core/rm/rm_event.hpp"
#include "core/rm/rm_status.hpp"

namespace rimu::metrics {

namespace {

/// HELP of each status counter (docs/consumers.md "status"); a counter not listed still
/// becomes a metric, with a generic HELP.
constexpr std::pair<std::string_view, std::string_view> counter_help[] = {
    {"samples", "IMU samples the RM core received."},
    {"edges", "Reed edges the RM core received."},
    {"edges_ok", "Reed closures accepted as control points."},
    {"edges_missed", "Reed closures missing where one was due."},
    {"edges_spurious", "Reed closures that fit no magnet."},
    {"edges_debounced", "Reed edges dropped by the debounce."},
    {"edges_lost", "Reed edges the source reported lost (sequence gaps)."},
    {"tracking_lost", "Times magnet tracking was lost."},
    {"outputs", "Outputs (imu messages) the RM core made."},
    {"frames", "Valid Xbus frames received, over every link so far."},
    {"bad_checksum", "Xbus frame candidates whose checksum failed."},
    {"resyncs", "Times Xbus sync was lost (runs of skipped bytes)."},
    {"bytes_skipped", "Bytes that belong to no valid Xbus frame."},
    {"oversize", "Xbus frame candidates announcing a payload above the maximum."},
    {"samples_lost", "IMU samples missing by the device's packet counter."},
    {"mtdata2_errors", "MTData2 payloads that failed to decode."},
    {"mtdata2_skipped", "MTData2 frames without time or motion data (skipped)."},
    {"bridge_edges_lost", "Bridge reed edges missing by the bridge's sequence numbers."},
    {"bridge_bad", "Bridge frames with a bad payload, level or repeated sequence number."},
    {"record_drops", "Recorder chunks lost to a full recorder queue."},
    {"record_errors", "Recorder write errors."},
    {"published", "UDP datagrams published (every copy counts)."},
    {"send_errors", "UDP sends that failed (full socket buffer, unreachable)."},
    {"requests", "Control socket datagrams from allowed sources."},
    {"request_errors", "Control socket error replies made."},
    {"errors_suppressed", "Control socket error replies not sent (rate or size)."},
    {"refused_sources", "Control socket datagrams from outside publish.allow."},
    {"refused_rate", "Control socket requests dropped for the host's request budget."},
    {"refused_cookie", "Control socket requests without a valid cookie (challenged)."},
    {"refused_proto", "Control socket protocol-1 requests (answered: upgrade)."},
    {"refused_full", "Subscriptions refused for publish.max_subscribers."},
    {"refused_host_full", "Subscriptions refused for publish.max_leases_per_host."},
    {"challenges", "Control socket challenges sent."},
    {"challenges_suppressed", "Control socket challenges not sent (rate or size)."},
    {"control_yields", "Control socket wake-ups that found a full batch waiting and yielded."},
    {"imu_messages", "imu messages made."},
    {"host_edges", "Host-timed reed edges (gpio or modem source)."},
    {"host_edges_dropped", "Host-timed reed edges dropped."},
};

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  return fmt::format("{}", v);
}

std::string escape_help(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

using Labels = std::initializer_list<std::pair<std::string_view, std::string_view>>;

class Page {
 public:
  void family(std::string_view name, std::string_view type, std::string_view help) {
    fmt::format_to(std::back_inserter(text_), "# HELP {} {}\n# TYPE {} {}\n", name, escape_help(help), name, type);
  }
  void sample(std::string_view name, Labels labels, std::string_view value) {
    text_ += name;
    if (labels.size() > 0) {
      text_ += '{';
      bool first = true;
      for (const auto& [k, v] : labels) {
        if (!first) text_ += ',';
        first = false;
        fmt::format_to(std::back_inserter(text_), "{}=\"{}\"", k, escape_label_value(v));
      }
      text_ += '}';
    }
    text_ += ' ';
    text_ += value;
    text_ += '\n';
  }
  void sample(std::string_view name, Labels labels, double v) { sample(name, labels, number(v)); }
  /// One family of one unlabelled sample.
  void single(std::string_view name, std::string_view type, std::string_view help, double v) {
    family(name, type, help);
    sample(name, {}, v);
  }
  /// A labelled gauge with one series per value in `values`, 1 for `current`.
  void one_of(std::string_view name, std::string_view help, std::string_view label,
              const std::vector<std::string_view>& values, std::string_view current) {
    family(name, "gauge", help);
    bool seen = false;
    for (const std::string_view v : values) {
      sample(name, {{label, v}}, v == current ? 1.0 : 0.0);
      seen = seen || v == current;
    }
    if (!seen && !current.empty()) sample(name, {{label, current}}, 1.0);  // a value newer than this list
  }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

// Typed reads that never throw: absent or mistyped is nullopt.
std::optional<double> num(const nlohmann::json& j, std::string_view key) {
  if (!j.is_object()) return std::nullopt;
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}
std::string str(const nlohmann::json& j, std::string_view key) {
  if (!j.is_object()) return {};
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) return {};
  return it->get<std::string>();
}
const nlohmann::json& obj(const nlohmann::json& j, std::string_view key) {
  static const nlohmann::json empty = nlohmann::json::object();
  if (!j.is_object()) return empty;
  const auto it = j.find(key);
  return it != j.end() && it->is_object() ? *it : empty;
}
/// A status [x, y] pair.
std::optional<std::array<double, 2>> pair_of(const nlohmann::json& j, std::string_view key) {
  if (!j.is_object()) return std::nullopt;
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 2 || !(*it)[0].is_number() || !(*it)[1].is_number())
    return std::nullopt;
  return std::array<double, 2>{(*it)[0].get<double>(), (*it)[1].get<double>()};
}
/// A counter's value as written: integers stay integers (exact up to 2^64).
std::string counter_value(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  return number(v.get<double>());
}

void per_axis(Page& p, std::string_view name, std::string_view help, const std::optional<std::array<double, 2>>& v) {
  p.family(name, "gauge", help);
  if (!v) return;
  p.sample(name, {{"axis", "x"}}, (*v)[0]);
  p.sample(name, {{"axis", "y"}}, (*v)[1]);
}

void optional_gauge(Page& p, std::string_view name, std::string_view help, std::optional<double> v) {
  p.family(name, "gauge", help);
  if (v) p.sample(name, {}, *v);
}

}  // namespace

std::string escape_label_value(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

std::string counter_metric_name(std::string_view key) {
  if (key == "subscribers") return "rimu_subscribers";
  return "rimu_" + std::string(key) + "_total";
}

std::string metrics_text(const nlohmann::json& st, const PageExtras& x) {
  Page p;
  // ---- the daemon ------------------------------------------------------------------------
  p.family("rimu_build_info", "gauge", "rimud's version (the value is always 1).");
  p.sample("rimu_build_info", {{"version", RIMU_VERSION}}, 1.0);
  p.single("rimu_start_time_seconds", "gauge", "UNIX time rimud started.", x.start_time_s);
  p.single("rimu_uptime_seconds", "gauge", "Seconds since rimud started.", x.uptime_s);
  optional_gauge(p, "rimu_host_time_seconds", "UNIX time of the status snapshot the page was made from.",
                 num(st, "host_time"));

  // ---- the link --------------------------------------------------------------------------
  const nlohmann::json& link = obj(st, "link");
  const bool up = link.is_object() && link.value("connected", false) == true;
  p.single("rimu_link_up", "gauge", "1 while the device link is connected.", up ? 1.0 : 0.0);
  p.family("rimu_link_info", "gauge", "The device link (the value is always 1).");
  p.sample("rimu_link_info", {{"transport", str(link, "transport")}}, 1.0);
  p.family("rimu_device_info", "gauge",
           "The device as the config handshake read it (empty until then; the value is always 1).");
  const std::string device_id = str(link, "device_id"), product = str(link, "product_code"),
                    firmware = str(link, "firmware");
  p.sample("rimu_device_info", {{"device_id", device_id}, {"product_code", product}, {"firmware", firmware}}, 1.0);

  // ---- states ----------------------------------------------------------------------------
  std::vector<std::string_view> states;
  for (const RmState s : {RmState::locked, RmState::spinup, RmState::rotating, RmState::stalled, RmState::lost})
    states.emplace_back(to_string(s));
  states.emplace_back("configuring");
  states.emplace_back("no_data");
  const std::string state = str(st, "state");
  p.one_of("rimu_rm_state", "The state of status: 1 for the current one.", "state", states, state);
  const std::string quality = str(st, "rm_quality");
  p.one_of("rimu_rm_quality", "rm_quality of status: good or degraded (1 for the current one).", "quality",
           {"good", "degraded"}, quality);
  std::vector<std::string_view> reasons;
  for (const RmCause c : {RmCause::not_rotating, RmCause::constants_unlearned, RmCause::platform_misfit,
                          RmCause::strong_motion, RmCause::no_standstill})
    reasons.emplace_back(to_string(c));
  p.one_of("rimu_rm_quality_reason", "Why rm_quality is degraded (1 for the current reason; all 0 while good).",
           "reason", reasons, quality == "degraded" ? str(st, "rm_quality_reason") : std::string());
  std::vector<std::string_view> vehicles;
  for (const VehicleState v : {VehicleState::unknown, VehicleState::standing, VehicleState::moving})
    vehicles.emplace_back(to_string(v));
  const std::string vehicle = str(st, "vehicle");
  p.one_of("rimu_vehicle_state", "What the vehicle-dynamics detector says of the vehicle (1 for the current one).",
           "state", vehicles, vehicle.empty() ? std::string(to_string(VehicleState::unknown)) : vehicle);

  // ---- the platform ------------------------------------------------------------------------
  p.family("rimu_revolutions_total", "counter", "Platform revolutions completed.");
  if (num(st, "rev")) p.sample("rimu_revolutions_total", {}, counter_value(st["rev"]));
  optional_gauge(p, "rimu_device_time_seconds", "Device time of the last sample.", num(st, "t"));
  optional_gauge(p, "rimu_revolution_period_seconds", "The last revolution's period.", num(st, "period_s"));
  optional_gauge(p, "rimu_platform_rate_radians_per_second", "The platform's rate, signed.",
                 num(st, "rate_rad_s"));

  // ---- bias estimates (sensor frame) -------------------------------------------------------
  const nlohmann::json& bias = obj(st, "bias");
  per_axis(p, "rimu_acc_bias_meters_per_second_squared", "In-plane accelerometer bias estimate, sensor frame.",
           pair_of(bias, "acc"));
  per_axis(p, "rimu_gyr_bias_radians_per_second", "In-plane gyro bias estimate, sensor frame.", pair_of(bias, "gyr"));
  optional_gauge(p, "rimu_axial_bias_radians_per_second", "Axial (z) gyro bias estimate.", num(bias, "axial_bias"));
  optional_gauge(p, "rimu_axial_scale_error_ratio", "Axial gyro relative scale error (0.001 = 0.1 %).",
                 num(bias, "axial_scale"));
  optional_gauge(p, "rimu_axial_acc_error_meters_per_second_squared",
                 "Axial accelerometer error (bias + scale x gravity) against normal gravity.", num(bias, "axial_acc"));
  optional_gauge(p, "rimu_in_plane_scale_error_ratio",
                 "In-plane accelerometers' common relative scale error against normal gravity (0.001 = 0.1 %).",
                 num(bias, "in_plane_scale"));

  // ---- learned installation constants ------------------------------------------------------
  p.family("rimu_magnet_angle_radians", "gauge", "Learned angle of each magnet (magnet 0 = 0).");
  if (st.is_object() && st.contains("magnets") && st["magnets"].is_array()) {
    const nlohmann::json& m = st["magnets"];
    for (std::size_t k = 0; k < m.size(); ++k)
      if (m[k].is_number()) p.sample("rimu_magnet_angle_radians", {{"magnet", std::to_string(k)}}, m[k].get<double>());
  }
  const nlohmann::json& inst = obj(st, "installation");
  p.single("rimu_calibration_loaded", "gauge", "1 when saved installation constants are in use.",
           inst.value("calibration_loaded", false) == true ? 1.0 : 0.0);
  per_axis(p, "rimu_gyr_coupling_ratio", "Learned in-plane gyro coupling to the platform rate.",
           pair_of(inst, "gyr_coupling"));
  optional_gauge(p, "rimu_coupling_revolutions", "Standing revolutions behind the gyro coupling.",
                 num(inst, "coupling_revs"));
  p.single("rimu_profile_learned", "gauge", "1 when the platform's rate profile is learned or loaded.",
           num(inst, "profile_revs") ? 1.0 : 0.0);
  optional_gauge(p, "rimu_profile_revolutions", "Standing revolutions behind the rate profile.",
                 num(inst, "profile_revs"));
  std::vector<std::string_view> acc_states;
  for (const GravityFitState a :
       {GravityFitState::no_site, GravityFitState::unobservable, GravityFitState::learning, GravityFitState::estimated,
        GravityFitState::held})
    acc_states.emplace_back(to_string(a));
  const std::string acc_state = str(inst, "axial_acc");
  p.one_of("rimu_axial_acc_state", "The axial accelerometer's estimate against normal gravity (1 for the current state).",
           "state", acc_states, acc_state.empty() ? std::string(to_string(GravityFitState::no_site)) : acc_state);
  const std::string scale_state = str(inst, "in_plane_scale");
  p.one_of("rimu_in_plane_scale_state",
           "The in-plane accelerometers' common scale estimate against normal gravity (1 for the current state).", "state",
           acc_states, scale_state.empty() ? std::string(to_string(GravityFitState::no_site)) : scale_state);
  std::vector<std::string_view> gs_states;
  for (const GSensitivityState g : {GSensitivityState::off, GSensitivityState::no_site, GSensitivityState::modulated,
                                    GSensitivityState::no_azimuth, GSensitivityState::learning,
                                    GSensitivityState::estimated})
    gs_states.emplace_back(to_string(g));
  const std::string gs_state = str(inst, "g_sensitivity");
  p.one_of("rimu_g_sensitivity_state",
           "The in-plane gyros' g-sensitivity estimate on a horizontal axis (1 for the current state).", "state",
           gs_states, gs_state.empty() ? std::string(to_string(GSensitivityState::no_site)) : gs_state);
  p.family("rimu_axial_bias_updates_total", "counter", "Standstill updates of the axial bias since start-up.");
  p.sample("rimu_axial_bias_updates_total", {}, num(inst, "axial_bias_updates").value_or(0.0));
  optional_gauge(p, "rimu_vibration_ratio", "Last segment's vibration: variance over the standing variance.",
                 num(inst, "vibration_ratio"));
  const std::optional<double> misfit_deg = num(inst, "platform_misfit_deg");
  optional_gauge(p, "rimu_platform_misfit_radians", "RMS error of the platform model at the control points.",
                 misfit_deg ? std::optional<double>(*misfit_deg * std::numbers::pi / 180.0) : std::nullopt);

  // ---- every status counter ----------------------------------------------------------------
  const nlohmann::json& counters = obj(st, "counters");
  for (const auto& [key, value] : counters.items()) {
    if (!value.is_number()) continue;
    std::string help = "status counter " + key + ".";
    for (const auto& [k, h] : counter_help)
      if (k == key) help = std::string(h);
    const std::string name = counter_metric_name(key);
    if (key == "subscribers") {
      p.family(name, "gauge", "Current subscribers of the control socket.");
    } else {
      p.family(name, "counter", help);
    }
    p.sample(name, {}, counter_value(value));
  }
  optional_gauge(p, "rimu_published_messages_per_second",
                 "Datagrams published per second between the last two status snapshots (>= 1 s apart).",
                 x.published_rate);

  // ---- the responder -----------------------------------------------------------------------
  const HttpCounters& h = x.http;
  p.family("rimu_metrics_responses_total", "counter", "HTTP responses of the metrics listener, by status code.");
  for (const auto& [code, n] : {std::pair<std::string_view, std::uint64_t>{"200", h.ok},
                                {"400", h.bad_request},
                                {"404", h.not_found},
                                {"405", h.bad_method},
                                {"431", h.too_large},
                                {"503", h.busy}})
    p.sample("rimu_metrics_responses_total", {{"code", code}}, std::to_string(n));
  p.family("rimu_metrics_refused_sources_total", "counter",
           "Metrics connections from outside publish.allow (closed without a reply).");
  p.sample("rimu_metrics_refused_sources_total", {}, std::to_string(h.refused_sources));
  p.family("rimu_metrics_timeouts_total", "counter", "Metrics connections closed for a request not complete in time.");
  p.sample("rimu_metrics_timeouts_total", {}, std::to_string(h.timeouts));
  return p.take();
}

}  // namespace rimu::metrics
