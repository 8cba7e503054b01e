#pragma once
// The few values the pipeline's stages hand each other besides the samples themselves
// (those go from the decoder to the core stage as ImuSample, from the engine to the output
// stage as Output): link changes, and the facts of a `status` message.
#include <cstdint>
#include <string>

#include "core/imu_sample.hpp"
#include "core/rm/rm_status.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

/// What happened to the link (in stream order with the data: everything runs on one thread).
enum class LinkChange : std::uint8_t { up, down, configuring, configured, configure_failed };
const char* to_string(LinkChange c);

struct LinkNote {
  LinkChange change = LinkChange::up;
  std::string text;          ///< up: the link's description; down/failed: why; configured: a summary
  std::string device_id;     ///< configured: "0E300123"
  std::string product_code;  ///< configured: "MTi-1-8A7G6"
  std::string firmware;      ///< configured: "1.2.3"
};

/// One decoded sample with the host-clock mapping at its arrival (held by the core stage
/// while a sample that went back waits for the next one).
struct SampleIn {
  ImuSample sample;
  double unix_offset = 0.0;  ///< UNIX time − device time (valid when has_time_map)
  bool has_time_map = false;
};

/// The input side's part of `status`.
struct CountersIn {
  xbus::FrameParserCounters frames;  ///< cumulative over every link
  xbus::StreamCounters stream;       ///< cumulative over every link
  bool link_up = false;
  bool configuring = false;
  double since_sample_s = -1.0;          ///< host seconds since the last sample (−1: none yet)
  std::uint64_t host_edges = 0;          ///< host-timed edges received (gpio/modem)
  std::uint64_t host_edges_dropped = 0;  ///< … dropped: no clock mapping yet, link down, too many waiting
};

/// The facts of one `status` message the stages know.
struct StatusOut {
  double t = 0.0;  ///< device time of the last sample (0 when none yet)
  RmStatus rm;
  CountersIn input;
};

}  // namespace rimu::pipeline
