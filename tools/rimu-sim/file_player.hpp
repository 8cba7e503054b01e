#pragma once
// rimu-sim --pty/--tcp --play FILE: a recorded Xbus stream played in real time (× --speed)
// to one reader through an Endpoint, with the emulated MTi-1 answering the configuration
// protocol — so a test can feed the live daemon the very bytes it replays.
#include <signal.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/sim/sim_options.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "tools/rimu-sim/cli.hpp"
#include "tools/rimu-sim/device_emulator.hpp"
#include "tools/rimu-sim/endpoint.hpp"
#include "tools/rimu-sim/pacer.hpp"
#include "tools/rimu-sim/realtime_player.hpp"
#include "tools/rimu-sim/tx_queue.hpp"

namespace rimu::sim {

/// What happened, for the summary on exit.
struct FilePlayStats {
  std::uint64_t bytes = 0;     ///< of the file handed to the line
  std::uint64_t steps = 0;     ///< steps (MTData2 frames with what preceded them) queued
  std::uint64_t pauses = 0;    ///< times playback waited for a reader / measurement state
  std::uint64_t requests = 0;  ///< host frames the emulator handled
};

/**
 * @brief Plays a byte stream verbatim, paced by its own SampleTimeFine.
 *
 * - The file is cut into steps: each ends with an MTData2 frame and carries every byte
 *   before it (bridge frames, other messages, garbage), so nothing is reordered or lost.
 *   Step k is due at (device-time span of the MTData2 frames so far) / speed after the
 *   start; where SampleTimeFine goes back (a device restart in the recording) or jumps
 *   ahead by more than max_step_s, the step takes the previous step's span instead.
 * - Not a byte is skipped: playback waits (and its clock with it) while no reader is
 *   connected (and for settle_s after one connects), while the emulated device is not measuring (waking up, or in config state
 *   after GoToConfig), while the reader's line rate is not the device's, and while the
 *   line does not take more (instead of dropping, as the simulator's device does). The
 *   output configuration the host sets is answered but does not change the file.
 * - At the end the queue is handed over (for up to a few seconds), then run() returns.
 */
class FilePlayer {
 public:
  /// Longest pause between two MTData2 frames that is played as recorded [s of stream].
  static constexpr double max_step_s = 5.0;
  /// A reader that just connected gets this long [s, wall] to set up its end of the line
  /// before playback goes on: rimud's serial transport flushes the line (TCIOFLUSH) right
  /// after opening it, which would discard what was already sent.
  static constexpr double settle_s = 0.25;

  /// `base_rate_hz` only sets the emulator's reported output configuration.
  FilePlayer(std::vector<std::uint8_t> bytes, Endpoint& endpoint, PlayOptions play, double base_rate_hz = 100.0,
             std::FILE* log = stderr);

  /// Plays the file once, or until `stop` becomes non-zero (signals are taken only while
  /// waiting, with `wait_mask`). Returns true when the whole file was handed over.
  bool run(const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask);

  const FilePlayStats& stats() const { return stats_; }

 private:
  struct Step {
    std::size_t end = 0;  ///< bytes [previous end, end) of the file
    double t = 0.0;       ///< stream time it is due at [s]
  };
  void cut_steps();
  bool ready();
  void serve(double wait_until, const sigset_t& wait_mask);
  void on_input(double now);
  void flush();

  std::vector<std::uint8_t> bytes_;
  Endpoint& endpoint_;
  PlayOptions play_;
  std::FILE* log_;
  DeviceEmulator emulator_;
  TxQueue tx_;
  xbus::FrameParser parser_;
  std::vector<Step> steps_;
  std::vector<std::uint8_t> in_;
  std::vector<pollfd> fds_;
  double origin_ = 0.0;  ///< wall time at which stream time 0 is due (moves on while waiting)
  double connected_at_ = 0.0;  ///< wall time the reader connected
  bool waiting_ = true;
  FilePlayStats stats_;
};

/// `--play FILE` on the endpoint live_run set up: reads FILE, plays it with the command
/// line's --speed, --baud and --wake-window, reports; the exit code (0; 64 with --loop or
/// --truth, which a recording has no use for; 66 FILE unreadable).
int play_file(const CommandLine& cl, const SimOptions& options, Endpoint& endpoint,
              const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask);

}  // namespace rimu::sim
