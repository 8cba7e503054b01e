#include "tools/rimu-sim/file_player.hpp"

#include <poll.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <optional>
#include <span>

#include "core/sim/sim_options.hpp"
#include "daemon/exit_status.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::sim {
namespace {

constexpr double idle_wait_s = 0.02;     ///< longest wait (notices readers, stop requests)
constexpr double final_drain_s = 5.0;    ///< at the end: time left to hand over the queue
constexpr std::size_t max_piece = 4096;  ///< bytes queued at once

}  // namespace

FilePlayer::FilePlayer(std::vector<std::uint8_t> bytes, Endpoint& endpoint, PlayOptions play, double base_rate_hz,
                       std::FILE* log)
    : bytes_(std::move(bytes)),
      endpoint_(endpoint),
      play_(play),
      log_(log),
      emulator_(OutputPlan::defaults(OutputOptions{}, base_rate_hz), base_rate_hz, play.baud, {}, play.wake_window_s) {
  endpoint_.set_idle_baud(emulator_.baud());
  cut_steps();
}

void FilePlayer::cut_steps() {
  xbus::FrameParser parser;
  double t = 0.0, last_span = 0.0;
  std::optional<std::uint32_t> last;
  std::size_t end = 0;
  parser.feed(bytes_, [&](const xbus::Frame& f) {
    if (f.mid != xbus::mtdata2_mid) return;
    const std::optional<std::uint32_t> stf = xbus::peek_sample_time_fine(f.payload);
    if (stf) {
      if (last) {
        const auto forward = static_cast<std::uint32_t>(*stf - *last);  // mod 2^32
        const double span = forward / 10000.0;
        if (forward < 0x80000000u && span <= max_step_s) last_span = span;
        t += last_span;  // back, or too far ahead: as long as the step before
      }
      last = stf;
    }
    end = static_cast<std::size_t>(f.offset + f.bytes.size());
    steps_.push_back({end, t});
  });
  if (end < bytes_.size()) steps_.push_back({bytes_.size(), t});  // what follows the last MTData2
}

bool FilePlayer::ready() {
  if (!endpoint_.connected() || !emulator_.measuring()) return false;
  if (Pacer::now() < connected_at_ + settle_s) return false;
  const std::optional<std::uint32_t> reader = endpoint_.reader_baud();
  return !reader || *reader == emulator_.baud();
}

bool FilePlayer::run(const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask) {
  const std::vector<std::uint8_t> wake = emulator_.power_on(Pacer::now());
  if (endpoint_.connected()) tx_.push_reply(wake);
  connected_at_ = Pacer::now();
  std::size_t next = 0;      // step
  std::size_t sent = 0;      // bytes of the file queued
  while (stop == 0 && next < steps_.size()) {
    const double now = Pacer::now();
    emulator_.on_time(now);
    if (!ready()) {
      if (!waiting_) {
        waiting_ = true;
        ++stats_.pauses;
      }
      double wake_at = now + idle_wait_s;
      if (const auto w = emulator_.wake_deadline()) wake_at = std::min(wake_at, *w);
      serve(wake_at, wait_mask);
      continue;
    }
    if (waiting_) {  // (re)start: the next step is due now
      waiting_ = false;
      origin_ = now - steps_[next].t / play_.speed;
      std::fprintf(log_, "rimu-sim: playing from byte %zu (step %zu of %zu)\n", sent, next, steps_.size());
    }
    // Queue what is due, as far as the line takes it.
    bool full = false;
    while (next < steps_.size() && origin_ + steps_[next].t / play_.speed <= now && !full) {
      while (sent < steps_[next].end) {
        const std::size_t n = std::min(max_piece, steps_[next].end - sent);
        if (!tx_.push_data(std::span<const std::uint8_t>(bytes_).subspan(sent, n))) {
          full = true;
          break;
        }
        sent += n;
      }
      if (!full) ++next;
    }
    flush();
    stats_.steps = next;
    stats_.bytes = sent - tx_.size();
    double wake_at = now + idle_wait_s;
    if (!full && next < steps_.size()) wake_at = std::min(wake_at, origin_ + steps_[next].t / play_.speed);
    if (full) {
      // The line is full: the clock waits with it (nothing is dropped).
      const double before = Pacer::now();
      serve(wake_at, wait_mask);
      origin_ += Pacer::now() - before;
    } else {
      serve(wake_at, wait_mask);
    }
  }
  const double until = Pacer::now() + final_drain_s;
  while (stop == 0 && endpoint_.connected() && !tx_.empty() && Pacer::now() < until) {
    serve(std::min(until, Pacer::now() + idle_wait_s), wait_mask);
  }
  stats_.steps = next;
  stats_.bytes = sent - tx_.size();
  return next == steps_.size() && tx_.empty();
}

void FilePlayer::serve(double wait_until, const sigset_t& wait_mask) {
  in_.clear();
  const LinkEvent event = wait_and_service(endpoint_, fds_, !tx_.empty(), wait_until, wait_mask, in_, log_);
  if (event == LinkEvent::connected) {
    connected_at_ = Pacer::now();
    std::fprintf(log_, "rimu-sim: reader connected (%s), device in %s state\n", endpoint_.describe().c_str(),
                 to_string(emulator_.state()));
  } else if (event == LinkEvent::disconnected) {
    std::fprintf(log_, "rimu-sim: reader gone (%s)\n", endpoint_.describe().c_str());
  }
  if (event != LinkEvent::none) parser_.reset();
  if (!in_.empty()) on_input(Pacer::now());
  flush();
}

void FilePlayer::on_input(double now) {
  parser_.feed(in_, [&](const xbus::Frame& f) {
    ++stats_.requests;
    const std::uint32_t baud = emulator_.baud();
    const std::vector<std::uint8_t> reply = emulator_.on_frame(f, now);
    if (!reply.empty()) tx_.push_reply(reply);
    if (emulator_.baud() != baud) endpoint_.set_idle_baud(emulator_.baud());
  });
  const std::string note = emulator_.take_note();
  if (!note.empty()) std::fprintf(log_, "rimu-sim: %s\n", note.c_str());
}

void FilePlayer::flush() {
  if (tx_.empty() || !endpoint_.connected()) return;
  if (!tx_.drain([&](std::span<const std::uint8_t> b) { return endpoint_.write_some(b); })) {
    endpoint_.disconnect();
    std::fprintf(log_, "rimu-sim: reader gone (%s)\n", endpoint_.describe().c_str());
  }
}

int play_file(const CommandLine& cl, const SimOptions& options, Endpoint& endpoint,
              const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask) {
  if (cl.loop || cl.truth) {
    std::fprintf(stderr, "rimu-sim: --play cannot be combined with %s\n", cl.loop ? "--loop" : "--truth");
    return EX_USAGE;
  }
  std::ifstream f(*cl.play, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "rimu-sim: cannot read %s\n", cl.play->c_str());
    return EX_NOINPUT;
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  PlayOptions play;
  play.speed = cl.speed;
  play.baud = cl.baud;
  play.wake_window_s = cl.wake_window_s;
  FilePlayer player(std::move(bytes), endpoint, play, options.sensor.rate_hz);
  const bool whole = player.run(stop, wait_mask);
  const FilePlayStats& s = player.stats();
  std::fprintf(stderr, "rimu-sim: %s: %llu bytes of %s played (%llu steps), %llu pauses, %llu requests\n",
               stop != 0 ? "stopped" : whole ? "file played" : "file not handed over completely",
               static_cast<unsigned long long>(s.bytes), cl.play->c_str(), static_cast<unsigned long long>(s.steps),
               static_cast<unsigned long long>(s.pauses), static_cast<unsigned long long>(s.requests));
  return EX_OK;
}

}  // namespace rimu::sim
