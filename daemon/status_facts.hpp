#pragma once
// The facts a `status` message is built from, each owned by the layer that knows it: the
// RM core's state and estimates, the codec's counters, the pipeline's, the link, the
// receiving end (subscribers; live: control socket, host time). The one builder is
// status_message() (daemon/message_format.hpp); live and replay both go through it
// (the output stage gathers the facts).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "core/rm/rm_status.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu {

struct LinkInfo {
  std::string transport;  ///< "serial:/dev/ttyUSB0@115200", "file:stream.bin", …
  bool connected = false;
  std::string device_id;  ///< from ReqDID when the session configured the device
  std::string product_code;
  std::string firmware;
  std::string last_error;  ///< what failed last and what to check
};

struct PipelineCounters {
  std::uint64_t record_drops = 0;  ///< recorder queue full
  std::uint64_t subscribers = 0;
  std::uint64_t published = 0;     ///< messages sent
  std::uint64_t send_errors = 0;
};

/// What only the running service knows (absent offline, so replay's status has none of it).
struct ServiceFacts {
  double host_time = 0.0;  ///< UNIX time the status was made
  std::uint64_t record_errors = 0;
  std::uint64_t requests = 0;
  std::uint64_t request_errors = 0;
  std::uint64_t errors_suppressed = 0;
  std::uint64_t refused_sources = 0;
  // The control socket's refusals by reason (docs/security.md) and its wake-ups.
  std::uint64_t refused_rate = 0;
  std::uint64_t refused_cookie = 0;
  std::uint64_t refused_proto = 0;
  std::uint64_t refused_full = 0;
  std::uint64_t refused_host_full = 0;
  std::uint64_t challenges = 0;
  std::uint64_t challenges_suppressed = 0;
  std::uint64_t control_yields = 0;
  std::uint64_t imu_messages = 0;
};

/// Seconds without a sample after which `status` says no_data.
inline constexpr double no_data_after_s = 2.0;

struct StatusFacts {
  double t = 0.0;  ///< device time of the last sample (left out while since_sample_s < 0)
  RmStatus rm;
  xbus::FrameParserCounters frames;  ///< over every link so far
  xbus::StreamCounters stream;
  bool link_up = false;
  bool configuring = false;
  double since_sample_s = -1.0;  ///< seconds since the last sample (−1: none yet) → no_data
  std::uint64_t host_edges = 0;  ///< host-timed edges (shown when any)
  std::uint64_t host_edges_dropped = 0;
  PipelineCounters pipeline;
  LinkInfo link;
  std::optional<ServiceFacts> service;
};

}  // namespace rimu
