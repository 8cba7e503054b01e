#pragma once
// What travels between the pipeline's stages (ARCHITECTURE.md "The way of one sample"):
// InputEvent from the input stage to the core stage, OutputEvent from the core stage to the
// output pump. Fixed-size values: copying one allocates nothing, so a queue can carry them
// (live, the stages call each other on one thread; tests/daemon/hot_path_alloc_test.cpp).
#include <cstdint>
#include <variant>

#include "core/imu_sample.hpp"
#include "core/output.hpp"
#include "core/reed_edge.hpp"
#include "core/rm/rm_status.hpp"
#include "daemon/pipeline/fixed_text.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

using ReasonText = FixedText<200>;

// ---- input stage → core stage --------------------------------------------------------

/// One decoded sample, with the host-clock mapping at its arrival.
struct SampleIn {
  ImuSample sample;
  double unix_offset = 0.0;  ///< UNIX time − device time (valid when has_time_map)
  bool has_time_map = false;
};

/// One reed edge (bridge frame, or a host-timed edge spliced into the stream).
struct EdgeIn {
  ReedEdge edge;
};

/// What happened to the link (in stream order with the data).
enum class LinkChange : std::uint8_t { up, down, configuring, configured, configure_failed };
const char* to_string(LinkChange c);

struct LinkIn {
  LinkChange change = LinkChange::up;
  ReasonText text;  ///< up: the link's description; down/failed: why; configured: a summary
  FixedText<24> device_id;     ///< configured: "0E300123"
  FixedText<40> product_code;  ///< configured: "MTi-1-8A7G6"
  FixedText<40> firmware;      ///< configured: "1.2.3"
};

/// The I/O thread's counters, periodically (paces the `status` messages).
struct CountersIn {
  xbus::FrameParserCounters frames;  ///< cumulative over every link
  xbus::StreamCounters stream;       ///< cumulative over every link
  bool link_up = false;
  bool configuring = false;
  double since_sample_s = -1.0;  ///< host seconds since the last sample (−1: none yet)
  std::uint64_t host_edges = 0;       ///< host-timed edges received (gpio/modem)
  std::uint64_t host_edges_dropped = 0;  ///< … dropped: no clock mapping yet, link down, queue full
};

using InputEvent = std::variant<SampleIn, EdgeIn, LinkIn, CountersIn>;

// ---- core stage → output pump --------------------------------------------------------

/// One compensated output; seq is assigned by the core, so queue drops show as gaps.
struct ImuOut {
  Output out;
  std::uint64_t seq = 0;
  double host_time = 0.0;
  bool has_host_time = false;
};

/// One device sample as reported (stream `imu_raw`), handed on only while someone wants
/// it; seq counts every sample the core stage took, so a drop shows as a gap.
struct ImuRawOut {
  ImuSample sample;
  std::uint64_t seq = 0;
  double host_time = 0.0;
  bool has_host_time = false;
};

/// One state change of the RM core (or of the core stage itself).
struct EventOut {
  double t = 0.0;  ///< device time (NaN: unknown)
  bool has_rm = false;  ///< an event of the RM core (`rm`); else the stage's own (`event`, `detail`)
  RmEvent rm;
  FixedText<40> event;
  ReasonText detail;
};

/// The facts of one `status` message.
struct StatusOut {
  double t = 0.0;  ///< device time of the last sample (0 when none yet)
  RmStatus rm;
  CountersIn input;
};

/// A link change passed on in order with the data.
struct LinkOut {
  LinkIn link;
  double t = 0.0;  ///< device time of the last sample (NaN: none yet)
};

using OutputEvent = std::variant<ImuOut, ImuRawOut, EventOut, StatusOut, LinkOut>;

}  // namespace rimu::pipeline
