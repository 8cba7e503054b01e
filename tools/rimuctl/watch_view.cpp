#include "tools/rimuctl/watch_view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ctime>

#include "core/units.hpp"

namespace rimu::ctl {
namespace {

using namespace std::chrono_literals;


constexpr auto imu_line_every = 5s;       ///< lines: one imu (and one imu_raw) summary line per 5 s at most
constexpr auto raw_rate_every = 1s;       ///< tty: the imu_raw rate over windows of 1 s
constexpr auto live_redraw_every = 100ms;  ///< tty: the live line at most 10 times a second
constexpr double history_every_s = 10.0;   ///< tty: a permanent status line per 10 s of device time
constexpr int default_width = 100;

std::string now_hms() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  return buf;
}

std::optional<double> number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

/// A number field right-aligned in `width` columns (format applied to value × scale), or
/// "-" in the same width when absent.
std::string num(const nlohmann::json& j, const char* key, const char* format, int width, double scale = 1.0) {
  const auto v = number(j, key);
  const std::string s = v ? fmt::format(fmt::runtime(format), *v * scale) : "-";
  return fmt::format("{:>{}}", s, width);
}

/// The elements of an array field, each right-aligned in `width` columns; `n` dashes when
/// absent (so the columns stay put before the first estimate).
std::string vec(const nlohmann::json& j, const char* key, const char* format, int width, std::size_t n,
                double scale = 1.0) {
  const auto it = j.find(key);
  std::string s;
  for (std::size_t k = 0; k < n; ++k) {
    std::string cell = "-";
    if (it != j.end() && it->is_array() && k < it->size() && (*it)[k].is_number()) {
      cell = fmt::format(fmt::runtime(format), (*it)[k].get<double>() * scale);
    }
    if (!s.empty()) s += ' ';
    s += fmt::format("{:>{}}", cell, width);
  }
  return s;
}

/// A string field, or `absent` when missing or not a string (never throws).
std::string text_of(const nlohmann::json& j, const char* key, const char* absent) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string(absent);
}

bool flag(const nlohmann::json& j, const char* key, bool absent) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() ? it->get<bool>() : absent;
}

std::string integer(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->dump() : std::string("-");
}

/// Columns of a UTF-8 string (code points; the view's own text has no wide characters).
std::size_t columns(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

}  // namespace

WatchView::WatchView(std::FILE* out, bool tty, int width, bool raw)
    : out_(out), tty_(tty), width_(width > 0 ? width : default_width), live_raw_(raw ? "raw     -/s" : "") {}

std::string WatchView::status_text(const nlohmann::json& s) {
  const nlohmann::json bias = s.value("bias", nlohmann::json::object());
  const nlohmann::json c = s.value("counters", nlohmann::json::object());
  const nlohmann::json link = s.value("link", nlohmann::json::object());
  std::string text = fmt::format(
      "t {} s  {:<10} rev {:>4}  period {} s  gyr bias {} °/h  acc bias {} mg  axial {} °/h  frames {} bad {}",
      num(s, "t", "{:.1f}", 7), text_of(s, "state", "?"), integer(s, "rev"), num(s, "period_s", "{:.3f}", 5),
      vec(bias, "gyr", "{:+.1f}", 7, 2, rad_s_to_deg_h), vec(bias, "acc", "{:+.2f}", 6, 2, m_s2_to_mg),
      num(bias, "axial_bias", "{:+.1f}", 7, rad_s_to_deg_h), integer(c, "frames"), integer(c, "bad_checksum"));
  if (link.is_object() && !flag(link, "connected", true)) text += "  link down";
  return text;
}

std::string WatchView::event_text(const nlohmann::json& e) {
  std::string text = fmt::format("{:<20}", text_of(e, "event", "?"));
  if (const auto t = number(e, "t")) text += fmt::format("  t {:.2f} s", *t);
  const std::string detail = text_of(e, "detail", "");
  if (!detail.empty()) text += "  " + detail;
  return text;
}

std::string WatchView::imu_text(const nlohmann::json& m, std::size_t count, std::optional<double> per_s) {
  std::string where = fmt::format("{:<4} rev {:>4}", flag(m, "rm", false) ? "rm" : "pass", integer(m, "rev"));
  if (m.contains("cp")) where += " cp " + integer(m, "cp");
  std::string text = fmt::format("t {} s  dt {} s  {}  acc {} m/s²  gyr {} °/s", num(m, "t", "{:.1f}", 7),
                                 num(m, "dt", "{:.3f}", 5), where, vec(m, "acc", "{:+.3f}", 6, 3),
                                 vec(m, "gyr", "{:+.4f}", 7, 3, rad_to_deg));
  if (count > 1) {
    text += fmt::format("  ({} imu", count);
    if (per_s) text += fmt::format(", {:.1f}/s", *per_s);
    text += ')';
  }
  return text;
}

std::string WatchView::raw_text(const nlohmann::json& m, std::size_t count, std::optional<double> per_s,
                                std::uint64_t missing) {
  std::string text = fmt::format("seq {:>8}  t {} s  acc {} m/s²  gyr {} °/s  sensor frame", integer(m, "seq"),
                                 num(m, "t", "{:.3f}", 9), vec(m, "acc", "{:+.3f}", 7, 3),
                                 vec(m, "gyr", "{:+.4f}", 9, 3, rad_to_deg));
  if (count > 1 || missing > 0) {
    text += fmt::format("  ({} raw", count);
    if (per_s) text += fmt::format(", {:.1f}/s", *per_s);
    text += fmt::format(", {} missing)", missing);
  }
  return text;
}

void WatchView::show(const nlohmann::json& m, Clock::time_point now) {
  const std::string type = text_of(m, "type", "");
  if (type == "status") {
    on_status(m, now);
  } else if (type == "event") {
    on_event(m);
  } else if (type == "imu") {
    on_imu(m, now);
  } else if (type == "imu_raw") {
    on_raw(m, now);
  }
  std::fflush(out_);
}

void WatchView::finish() {
  if (tty_ && live_shown_) {
    std::fputc('\n', out_);
    live_shown_ = false;
  }
  std::fflush(out_);
}

void WatchView::on_status(const nlohmann::json& s, Clock::time_point now) {
  const std::string state = text_of(s, "state", "?");
  const bool changed = state != last_state_;
  last_state_ = state;
  const std::string text = status_text(s);
  if (!tty_) {
    line("status", text);
    return;
  }
  // The imu rate over the time since the last status.
  if (imu_window_start_ != Clock::time_point{} && now > imu_window_start_) {
    imu_rate_ = static_cast<double>(imu_since_) / std::chrono::duration<double>(now - imu_window_start_).count();
  }
  imu_since_ = 0;
  imu_window_start_ = now;
  const auto t = number(s, "t");
  if (changed || (t && (!last_history_t_ || *t - *last_history_t_ >= history_every_s))) {
    if (t) last_history_t_ = t;
    line("status", text);
  }
  live_status_ = text;
  last_live_ = now;
  redraw_live();
}

void WatchView::on_event(const nlohmann::json& e) { line("event", event_text(e)); }

void WatchView::on_imu(const nlohmann::json& m, Clock::time_point now) {
  ++imu_since_;
  if (!tty_) {
    if (imu_shown_ && now - last_imu_line_ < imu_line_every) return;
    std::optional<double> per_s;
    if (imu_shown_) per_s = static_cast<double>(imu_since_) / std::chrono::duration<double>(now - last_imu_line_).count();
    line("imu", imu_text(m, imu_since_, per_s));
    imu_since_ = 0;
    imu_shown_ = true;
    last_imu_line_ = now;
    return;
  }
  if (imu_window_start_ == Clock::time_point{}) imu_window_start_ = now;
  live_imu_ = fmt::format("imu {:>4}/s", imu_rate_ ? fmt::format("{:.0f}", *imu_rate_) : "-");
  if (live_shown_ && now - last_live_ < live_redraw_every) return;
  last_live_ = now;
  redraw_live();
}

void WatchView::on_raw(const nlohmann::json& m, Clock::time_point now) {
  ++raw_since_;
  const auto seq = m.find("seq");
  if (seq != m.end() && seq->is_number_unsigned()) {
    const std::uint64_t s = seq->get<std::uint64_t>();
    if (raw_seq_ && s > *raw_seq_ + 1) raw_missing_ += s - *raw_seq_ - 1;
    raw_seq_ = s;
  }
  if (!tty_) {
    if (raw_shown_ && now - last_raw_line_ < imu_line_every) return;
    std::optional<double> per_s;
    if (raw_shown_) per_s = static_cast<double>(raw_since_) / std::chrono::duration<double>(now - last_raw_line_).count();
    line("imu_raw", raw_text(m, raw_since_, per_s, raw_missing_));
    raw_since_ = 0;
    raw_shown_ = true;
    last_raw_line_ = now;
    return;
  }
  if (raw_window_start_ == Clock::time_point{}) raw_window_start_ = now;
  if (now - raw_window_start_ >= raw_rate_every) {
    raw_rate_ = static_cast<double>(raw_since_) / std::chrono::duration<double>(now - raw_window_start_).count();
    raw_since_ = 0;
    raw_window_start_ = now;
  }
  live_raw_ = fmt::format("raw {:>5}/s", raw_rate_ ? fmt::format("{:.0f}", *raw_rate_) : "-");
  if (raw_missing_ > 0) live_raw_ += fmt::format(" ({} missing)", raw_missing_);
  if (live_shown_ && now - last_live_ < live_redraw_every) return;
  last_live_ = now;
  redraw_live();
}

void WatchView::line(const std::string& kind, const std::string& text) {
  if (tty_ && live_shown_) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "%s %-7s %s\n", now_hms().c_str(), kind.c_str(), text.c_str());
  live_shown_ = false;
  if (tty_) redraw_live();
}

void WatchView::redraw_live() {
  if (!tty_ || (live_status_.empty() && live_imu_.empty() && live_raw_.empty())) return;
  std::string text = now_hms() + " live    " + (live_imu_.empty() ? "imu    -/s" : live_imu_);
  if (!live_raw_.empty()) text += "  " + live_raw_;
  text += "  " + live_status_;
  std::fputs("\r\033[K", out_);
  std::fputs(fit(text).c_str(), out_);
  live_shown_ = true;
}

std::string WatchView::fit(const std::string& text) const {
  const std::size_t max = width_ > 1 ? static_cast<std::size_t>(width_ - 1) : 1;
  if (columns(text) <= max) return text;
  std::string out;
  std::size_t n = 0;
  for (const char c : text) {
    const bool starts = (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    if (starts && ++n > max) break;
    out += c;
  }
  return out;
}

}  // namespace rimu::ctl
