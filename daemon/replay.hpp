#pragma once
// `rimud --replay`: an Xbus byte stream through the live daemon's Pipeline (InputStage →
// CoreStage → OutputStage), on one thread, as fast as it goes, with a JsonlSink where the
// Publisher would be: every published message is written as one JSON line. The file is one
// link (no link events); there is no host clock (no host_time, no host-timed edges: a
// recording already holds them spliced in as bridge frames). `status` comes every
// status_period_s of device time and once at the end.
#include <cstdio>
#include <string>

#include "core/rm/rm_options.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu {

struct ReplayOptions {
  RmOptions rm;
  xbus::StreamDecoderOptions stream;
  double status_period_s = 1.0;  ///< of device time; 0: only the final status
  /// `--state DIR`: read DIR/calibration.json at the start, write it when constants are
  /// learned (empty: neither).
  std::string state_dir;
  /// `--raw`: write every device sample as an `imu_raw` line too.
  bool raw = false;
};

struct ReplayResult {
  std::uint64_t bytes = 0;
  std::uint64_t samples = 0;
  std::uint64_t outputs = 0;
  std::uint64_t messages = 0;  ///< lines written
};

/// Replays `in` (an open stream) to `out`; `source_name` names the input in status.link.
ReplayResult replay(std::FILE* in, std::FILE* out, const std::string& source_name,
                    const ReplayOptions& options);

}  // namespace rimu
