#pragma once
// The `status` message assembled from the facts each layer owns: the RM core's state and
// estimates, the codec's counters, the pipeline's queue drops, the link and subscribers.
#include <cstdint>
#include <nlohmann/json.hpp>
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
  std::uint64_t input_drops = 0;   ///< I/O → core queue full
  std::uint64_t output_drops = 0;  ///< core → publisher queue full
  std::uint64_t record_drops = 0;  ///< recorder queue full
  std::uint64_t subscribers = 0;
  std::uint64_t published = 0;     ///< messages sent
  std::uint64_t send_errors = 0;
};

/// The whole `status` message.
nlohmann::json status_report(double t, const RmStatus& rm, const xbus::FrameParserCounters& frames,
                             const xbus::StreamCounters& stream, const PipelineCounters& pipeline,
                             const LinkInfo& link);

}  // namespace rimu
