#pragma once
// The compact human view of `rimuctl watch` (the default, without --json).
//
// Two layouts of the same content:
//  * lines (stdout is not a terminal: a log, a pipe, CI): one line per status (rimud sends
//    one per publish.status_period_s, 1 s by default), one per event, and the imu stream
//    summarised to one line every few seconds. Plain text, fixed columns, no control
//    characters, so the state and the bias estimates read down the page. imu_raw (every
//    device sample as reported, 100–1000 Hz) is summarised the same way, one line every
//    few seconds with its rate and the samples missing by seq.
//  * tty (stdout is a terminal): one live line rewritten in place (state, device time,
//    revolution, period, bias estimates, imu rate), truncated to the terminal width; events
//    and state changes, and a status every 10 s of device time, are printed above it as
//    permanent lines so the history stays on the screen. With imu_raw the live line also
//    shows its rate (over the last second) and, once some went missing, how many.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rimu::ctl {

class WatchView {
 public:
  using Clock = std::chrono::steady_clock;

  /// `tty`: the refreshing layout; `width`: the terminal's columns (0: unknown, 100 taken);
  /// `raw`: imu_raw is subscribed (the live line has room for its rate from the start).
  WatchView(std::FILE* out, bool tty, int width = 0, bool raw = false);

  /// Shows one message of rimud (status, event, imu or imu_raw; others are ignored). `now` is the
  /// wall clock that paces the imu summary and the live line.
  void show(const nlohmann::json& m, Clock::time_point now);

  /// Ends the live line (tty) so the shell prompt starts on a fresh line. Idempotent.
  void finish();

  /// The text of a status as the view shows it (no time prefix, no newline).
  static std::string status_text(const nlohmann::json& status);
  /// The text of an event (no time prefix, no newline).
  static std::string event_text(const nlohmann::json& event);
  /// The text of an imu message; `count`/`per_s` summarise the imu since the last line.
  static std::string imu_text(const nlohmann::json& imu, std::size_t count, std::optional<double> per_s);
  /// The text of an imu_raw message: seq, device time, acc (m/s²) and gyr (°/s) in the sensor
  /// frame; `count`/`per_s` summarise the imu_raw since the last line, `missing` is the
  /// number of samples missing by seq since the watch began.
  static std::string raw_text(const nlohmann::json& raw, std::size_t count, std::optional<double> per_s,
                              std::uint64_t missing);

  /// imu_raw samples missing by seq (gaps) since the watch began.
  std::uint64_t raw_missing() const { return raw_missing_; }

 private:
  void on_status(const nlohmann::json& s, Clock::time_point now);
  void on_event(const nlohmann::json& e);
  void on_imu(const nlohmann::json& m, Clock::time_point now);
  void on_raw(const nlohmann::json& m, Clock::time_point now);
  /// A permanent line (tty: above the live line, which is redrawn after it).
  void line(const std::string& kind, const std::string& text);
  void redraw_live();
  std::string fit(const std::string& text) const;

  std::FILE* out_;
  bool tty_;
  int width_;

  std::string last_state_;
  std::optional<double> last_history_t_;  ///< tty: device time of the last permanent status line
  std::string live_status_;               ///< tty: the status part of the live line
  std::string live_imu_;                  ///< tty: the imu part of the live line
  bool live_shown_ = false;
  Clock::time_point last_live_{};

  std::size_t imu_since_ = 0;       ///< imu since the last imu line (lines) / rate window (tty)
  bool imu_shown_ = false;
  Clock::time_point imu_window_start_{};
  Clock::time_point last_imu_line_{};
  std::optional<double> imu_rate_;  ///< tty: imu/s over the last window

  std::size_t raw_since_ = 0;       ///< imu_raw since the last imu_raw line (lines) / rate window (tty)
  bool raw_shown_ = false;
  Clock::time_point raw_window_start_{};
  Clock::time_point last_raw_line_{};
  std::optional<double> raw_rate_;  ///< tty: imu_raw/s over the last second
  std::optional<std::uint64_t> raw_seq_;  ///< the last imu_raw seq
  std::uint64_t raw_missing_ = 0;
  std::string live_raw_;            ///< tty: the imu_raw part of the live line
};

}  // namespace rimu::ctl
