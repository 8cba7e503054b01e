#include "daemon/message_format.hpp"

#include "core/units.hpp"
#include "daemon/event_text.hpp"

#include <fmt/compile.h>

#include <cmath>
#include <iterator>

namespace rimu {
namespace {

void append_vec(fmt::memory_buffer& b, const char* key, const Eigen::Vector3d& v) {
  fmt::format_to(std::back_inserter(b), FMT_COMPILE(",\"{}\":[{:.9g},{:.9g},{:.9g}]"), key, v.x(),
                 v.y(), v.z());
}

nlohmann::json vec_json(const Eigen::Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); }

}  // namespace

std::string_view ImuFormatter::format(const Output& out, std::uint64_t seq,
                                      std::optional<double> host_time) {
  buf_.clear();
  auto it = std::back_inserter(buf_);
  fmt::format_to(it, FMT_COMPILE("{{\"type\":\"imu\",\"v\":1,\"seq\":{},\"t\":{:.6f},\"dt\":{:.6f}"),
                 seq, to_seconds(out.t_ns), out.dt);
  append_vec(buf_, "acc", out.acc);
  append_vec(buf_, "gyr", out.gyr);
  append_vec(buf_, "dv", out.dv);
  append_vec(buf_, "dth", out.dth);
  if (out.has_var) {
    append_vec(buf_, "dth_var", out.dth_var);
    append_vec(buf_, "dv_var", out.dv_var);
  }
  fmt::format_to(it, FMT_COMPILE(",\"mode\":\"{}\",\"rm\":{},\"rev\":{}"), to_string(out.mode),
                 out.rm ? "true" : "false", out.rev);
  if (out.cp >= 0) fmt::format_to(it, FMT_COMPILE(",\"cp\":{}"), out.cp);
  if (host_time) fmt::format_to(it, FMT_COMPILE(",\"host_time\":{:.6f}"), *host_time);
  buf_.push_back('}');
  return {buf_.data(), buf_.size()};
}

std::string_view ImuRawFormatter::format(const ImuSample& sample, std::uint64_t seq,
                                         std::optional<double> host_time) {
  buf_.clear();
  auto it = std::back_inserter(buf_);
  fmt::format_to(it, FMT_COMPILE("{{\"type\":\"imu_raw\",\"v\":1,\"seq\":{},\"t\":{:.6f}"), seq, to_seconds(sample.t_ns));
  append_vec(buf_, "acc", sample.acc);
  append_vec(buf_, "gyr", sample.gyr);
  if (host_time) fmt::format_to(it, FMT_COMPILE(",\"host_time\":{:.6f}"), *host_time);
  buf_.push_back('}');
  return {buf_.data(), buf_.size()};
}

nlohmann::json status_message(const StatusFacts& f) {
  const RmStatus& st = f.rm;
  const bool no_data = !f.link_up || f.since_sample_s < 0 || f.since_sample_s > no_data_after_s;
  const char* state = f.configuring ? "configuring" : no_data ? "no_data" : to_string(st.state);
  nlohmann::json j = {{"type", "status"}, {"v", message_version}, {"state", state}, {"rev", st.rev}};
  if (f.since_sample_s >= 0) j["t"] = f.t;
  if (st.period_s > 0.0) {
    j["period_s"] = st.period_s;
    j["rate_rad_s"] = st.rate_rad_s;
  }
  nlohmann::json bias = nlohmann::json::object();
  if (st.bias_valid) {
    bias["acc"] = vec_json(st.acc_bias);
    bias["gyr"] = vec_json(st.gyr_bias);
  }
  if (st.axial_bias_valid) bias["axial_bias"] = st.axial_bias;
  if (st.axial_scale_valid) bias["axial_scale"] = st.axial_scale;
  if (st.axial_acc_state == GravityFitState::estimated) bias["axial_acc"] = st.axial_acc;
  if (st.in_plane_scale_state == GravityFitState::estimated) bias["in_plane_scale"] = st.in_plane_scale;
  j["bias"] = std::move(bias);
  nlohmann::json magnets = nlohmann::json::array();
  for (int k = 0; k < st.magnets && k < RmStatus::max_magnets; ++k) {
    magnets.push_back(st.magnet_angles[static_cast<std::size_t>(k)]);
  }
  j["magnets"] = std::move(magnets);
  if (st.vehicle != VehicleState::unknown) j["vehicle"] = to_string(st.vehicle);
  j["rm_quality"] = st.rm_good ? "good" : "degraded";
  if (!st.rm_good) j["rm_quality_reason"] = to_string(st.rm_quality_reason);
  nlohmann::json inst = {{"calibration_loaded", st.calibration_loaded}};
  if (st.coupling_valid) {
    inst["gyr_coupling"] = vec_json(st.gyr_coupling);
    inst["coupling_revs"] = st.coupling_revs;
    if (st.coupling_source != RmCause::none) inst["coupling_source"] = to_string(st.coupling_source);
  }
  if (st.axial_bias_updates > 0) inst["axial_bias_updates"] = st.axial_bias_updates;
  if (st.motion_ratio > 0.0) inst["vibration_ratio"] = st.motion_ratio;
  if (st.profile_valid) inst["profile_revs"] = st.profile_revs;
  if (st.platform_misfit_rad > 0.0) inst["platform_misfit_deg"] = st.platform_misfit_rad * rad_to_deg;
  if (st.waiting_for && *st.waiting_for) inst["waiting_for"] = st.waiting_for;
  // The axial accelerometer against normal gravity: no_site | unobservable | learning | estimated | held.
  inst["axial_acc"] = to_string(st.axial_acc_state);
  if (st.axial_acc_state == GravityFitState::estimated || st.axial_acc_state == GravityFitState::held)
    inst["axial_acc_standing_s"] = st.axial_acc_s;
  if (std::isfinite(st.axial_acc_next_start)) inst["axial_acc_next_start"] = st.axial_acc_next_start;
  // The in-plane accelerometers' common scale against normal gravity (a horizontal axis).
  inst["in_plane_scale"] = to_string(st.in_plane_scale_state);
  if (st.in_plane_scale_state == GravityFitState::estimated) inst["in_plane_scale_standing_s"] = st.in_plane_scale_s;
  // The in-plane gyros' g-sensitivity that the rotation leaves (a horizontal axis):
  // off | no_site | modulated | no_azimuth | learning | estimated; (s, a) in °/s/g, a null when
  // not measured.
  inst["g_sensitivity"] = to_string(st.g_sensitivity_state);
  if (st.g_sensitivity_state == GSensitivityState::estimated) {
    const double k = rad_to_deg * standard_gravity;
    inst["g_sensitivity_dps_per_g"] = {st.g_sensitivity.x() * k, st.g_sensitivity_a_known ? nlohmann::json(st.g_sensitivity.y() * k) : nlohmann::json()};
    inst["g_sensitivity_standing_s"] = st.g_sensitivity_s;
  }
  // Standstill readings refused as motion the detector missed (absent while none were).
  if (st.refused_axial_gyro + st.refused_axial_acc + st.refused_in_plane_scale + st.refused_g_sensitivity > 0)
    inst["standstill_refused"] = {{"axial_gyro", st.refused_axial_gyro},
                                  {"axial_acc", st.refused_axial_acc},
                                  {"in_plane_scale", st.refused_in_plane_scale},
                                  {"g_sensitivity", st.refused_g_sensitivity}};
  j["installation"] = std::move(inst);

  const RmCounters& rc = st.counters;
  const PipelineCounters& pc = f.pipeline;
  nlohmann::json c = {{"samples", rc.samples},
                      {"edges", rc.edges},
                      {"edges_ok", rc.edges_ok},
                      {"edges_missed", rc.closures_missed},
                      {"edges_spurious", rc.closures_spurious},
                      {"edges_debounced", rc.edges_debounced},
                      {"edges_lost", rc.edges_lost},
                      {"tracking_lost", rc.tracking_lost},
                      {"outputs", rc.outputs},
                      {"frames", f.frames.frames},
                      {"bad_checksum", f.frames.bad_checksum},
                      {"resyncs", f.frames.resyncs},
                      {"bytes_skipped", f.frames.bytes_skipped},
                      {"oversize", f.frames.oversize},
                      {"samples_lost", f.stream.lost_samples},
                      {"mtdata2_errors", f.stream.mtdata2_errors},
                      {"mtdata2_skipped", f.stream.no_time + f.stream.no_motion},
                      {"bridge_edges_lost", f.stream.lost_edges},
                      {"bridge_bad", f.stream.bad_edges},
                      {"record_drops", pc.record_drops},
                      {"subscribers", pc.subscribers},
                      {"published", pc.published},
                      {"send_errors", pc.send_errors}};
  if (f.host_edges > 0 || f.host_edges_dropped > 0) {
    c["host_edges"] = f.host_edges;
    c["host_edges_dropped"] = f.host_edges_dropped;
  }
  if (f.service) {
    const ServiceFacts& s = *f.service;
    j["host_time"] = s.host_time;
    c["record_errors"] = s.record_errors;
    c["requests"] = s.requests;
    c["request_errors"] = s.request_errors;
    c["errors_suppressed"] = s.errors_suppressed;
    c["refused_sources"] = s.refused_sources;
    c["refused_rate"] = s.refused_rate;
    c["refused_cookie"] = s.refused_cookie;
    c["refused_proto"] = s.refused_proto;
    c["refused_full"] = s.refused_full;
    c["refused_host_full"] = s.refused_host_full;
    c["challenges"] = s.challenges;
    c["challenges_suppressed"] = s.challenges_suppressed;
    c["control_yields"] = s.control_yields;
    c["imu_messages"] = s.imu_messages;
  }
  j["counters"] = std::move(c);

  const LinkInfo& link = f.link;
  nlohmann::json l = {{"transport", link.transport}, {"connected", link.connected}};
  if (!link.device_id.empty()) l["device_id"] = link.device_id;
  if (!link.product_code.empty()) l["product_code"] = link.product_code;
  if (!link.firmware.empty()) l["firmware"] = link.firmware;
  if (!link.last_error.empty()) l["last_error"] = link.last_error;
  j["link"] = std::move(l);
  return j;
}

nlohmann::json event_message(double t, std::string_view event, std::string_view detail) {
  nlohmann::json j = {{"type", "event"}, {"v", message_version}, {"event", event}};
  if (std::isfinite(t)) j["t"] = t;
  if (!detail.empty()) j["detail"] = detail;
  return j;
}

nlohmann::json event_message(const RmEvent& ev) {
  nlohmann::json j = event_message(ev.t, to_string(ev.kind), event_detail(ev));
  j.update(event_fields(ev));
  return j;
}

nlohmann::json error_message(std::string_view code, std::string_view msg) {
  return {{"type", "error"}, {"v", message_version}, {"code", code}, {"msg", msg}};
}

nlohmann::json ack_message(std::string_view cmd) {
  return {{"type", "ack"}, {"v", message_version}, {"cmd", cmd}};
}

nlohmann::json version_message() {
  return {{"type", "version"}, {"v", message_version}, {"version", RIMU_VERSION},
          {"proto", protocol_version}};
}

}  // namespace rimu
