#pragma once
// rimu-sim --pty / --tcp: plays the simulated stream in real time to one reader through an
// Endpoint, with the emulated MTi-1 answering the configuration protocol.
#include <signal.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "core/sim/simulator.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "tools/rimu-sim/device_emulator.hpp"
#include "tools/rimu-sim/endpoint.hpp"
#include "tools/rimu-sim/live_encoder.hpp"
#include "tools/rimu-sim/pacer.hpp"
#include "tools/rimu-sim/truth_writer.hpp"
#include "tools/rimu-sim/tx_queue.hpp"
#include "tools/rimu-sim/write_log.hpp"

namespace rimu::sim {

/// How to play.
struct PlayOptions {
  double speed = 1.0;           ///< × real time
  bool loop = false;            ///< restart the stream at its end (time keeps counting up)
  std::uint32_t baud = 115200;  ///< the line rate the emulated device starts with
  double wake_window_s = 0.5;   ///< after WakeUp: how long a WakeUpAck keeps the device in config
};

/// What happened, for the summary on exit.
struct PlayStats {
  std::uint64_t samples = 0;        ///< simulated samples (the platform keeps turning in config state)
  std::uint64_t packets = 0;        ///< MTData2 packets the device produced while measuring
  std::uint64_t sent = 0;           ///< … handed to the line
  std::uint64_t dropped = 0;        ///< … lost because the reader did not keep up (buffer full)
  std::uint64_t unsent = 0;         ///< … produced while no reader was connected
  std::uint64_t edges_sent = 0;     ///< bridge ReedEdge frames handed to the line
  std::uint64_t edges_lost = 0;     ///< … lost: no reader, buffer full, or no frame to time them from
  std::uint64_t connections = 0;    ///< readers served
  std::uint64_t requests = 0;       ///< host messages handled
  std::uint64_t garbled = 0;        ///< frames lost either way: the reader's line rate was not the device's
};

/**
 * @brief The real-time loop.
 *
 * One thread, one ppoll(): sample i is produced at the absolute monotonic deadline
 * start + t_i / speed (late steps are caught up at once, in bounded batches so requests are
 * still served); the emulator sees every host frame as it arrives; frames go through a
 * TxQueue so a reader that stops reading costs drops, never a stall. Simulated time runs
 * on in config state and without a reader: samples not sent are simply not sent. The
 * queue is handed to the line after every step, so a catch-up batch drops nothing a
 * reading reader would have got. When the reader's line rate (Endpoint::reader_baud()) is
 * not the device's, nothing gets through either way (a UART at the wrong rate reads
 * garbage): after SetBaudrate the host must switch its end of the line too.
 */
class RealtimePlayer {
 public:
  RealtimePlayer(const SimOptions& options, Endpoint& endpoint, PlayOptions play, std::FILE* log = stderr);

  /// Every simulated step also goes to `truth` (not with loop: its times follow simulator()).
  void set_truth(TruthWriter* truth) { truth_ = truth; }
  /// Every stream frame handed to the line also goes to `log` (--write-log).
  void set_write_log(WriteLog* log) { write_log_ = log; }

  /// Plays until the stream ends (unless looping) or `stop` becomes non-zero. Signals are
  /// received only while waiting, with `wait_mask` as the signal mask (ppoll), so a stop
  /// request is never missed. Returns false on a truth write error.
  bool run(const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask);

  const PlayStats& stats() const { return stats_; }
  const Simulator& simulator() const { return *sim_; }

 private:
  void play(const SimStep& step);
  void restart_stream();
  void serve(double wait_until, const sigset_t& wait_mask);
  void on_link(LinkEvent event);
  void on_input(double now);
  void flush();
  void log_notes();
  void send_edges(double limit);
  bool line_matches();
  void push_reply(const std::vector<std::uint8_t>& reply);

  SimOptions options_;
  Endpoint& endpoint_;
  PlayOptions play_;
  TruthWriter* truth_ = nullptr;
  WriteLog* write_log_ = nullptr;
  std::vector<LiveEncoder::TakenEdge> taken_;
  std::FILE* log_;
  std::unique_ptr<Simulator> sim_;
  Pacer pacer_;
  LiveEncoder encoder_;
  DeviceEmulator emulator_;
  TxQueue tx_;
  xbus::FrameParser parser_;
  SimStep step_;
  bool have_step_ = false;
  double time_offset_ = 0.0;         ///< stream time of the current loop's first sample
  std::uint64_t index_offset_ = 0;   ///< global index of the current loop's first sample
  std::uint64_t edge_offset_ = 0;    ///< edges of the earlier loops
  std::uint64_t edges_this_loop_ = 0;
  std::vector<std::uint8_t> frame_;
  std::vector<std::vector<std::uint8_t>> edge_frames_;
  std::vector<std::uint8_t> in_;
  std::vector<pollfd> fds_;
  bool ok_ = true;
  bool dropping_ = false;      ///< a drop was logged for this reader
  bool rate_mismatch_ = false;  ///< the reader's line rate is not the device's (logged)
  PlayStats stats_;
};

}  // namespace rimu::sim
