#pragma once
// `rimud --replay`: an Xbus byte stream through the same stages the daemon runs
// (StreamDecoder → RmEngine → message formatting), on one thread, as fast as it goes;
// every published message is written as one JSON line.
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
