#include "daemon/status_report.hpp"

#include "daemon/message_format.hpp"

namespace rimu {

nlohmann::json status_report(double t, const RmStatus& rm, const xbus::FrameParserCounters& frames,
                             const xbus::StreamCounters& stream, const PipelineCounters& pipeline,
                             const LinkInfo& link) {
  nlohmann::json j = status_message(t, rm);
  nlohmann::json& c = j["counters"];
  c["frames"] = frames.frames;
  c["bad_checksum"] = frames.bad_checksum;
  c["resyncs"] = frames.resyncs;
  c["bytes_skipped"] = frames.bytes_skipped;
  c["oversize"] = frames.oversize;
  c["samples_lost"] = stream.lost_samples;
  c["mtdata2_errors"] = stream.mtdata2_errors;
  c["mtdata2_skipped"] = stream.no_time + stream.no_motion;
  c["bridge_edges_lost"] = stream.lost_edges;
  c["bridge_bad"] = stream.bad_edges;
  c["queue_drops"] = pipeline.input_drops + pipeline.output_drops;
  c["record_drops"] = pipeline.record_drops;
  c["subscribers"] = pipeline.subscribers;
  c["published"] = pipeline.published;
  c["send_errors"] = pipeline.send_errors;
  nlohmann::json l = {{"transport", link.transport}, {"connected", link.connected}};
  if (!link.device_id.empty()) l["device_id"] = link.device_id;
  if (!link.product_code.empty()) l["product_code"] = link.product_code;
  if (!link.firmware.empty()) l["firmware"] = link.firmware;
  if (!link.last_error.empty()) l["last_error"] = link.last_error;
  j["link"] = std::move(l);
  return j;
}

}  // namespace rimu
