// rimuctl watch's human view (tools/rimuctl/watch_view.*) against the real rimud: the plain
// lines a log or CI sees when stdout is not a terminal (and with --lines), and the live line
// refreshed in place on a terminal (run here on a pseudo-terminal). The content is checked
// against what a --json watcher received at the same time: the same statuses, states,
// bias estimates and events, in the same order. No assertion depends on the wall clock.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/units.hpp"
#include "tests/support/background_process.hpp"
#include "tests/integration/json_lines.hpp"
#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

constexpr double deg_h = rad_s_to_deg_h;
constexpr double mg = m_s2_to_mg;


std::size_t columns(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

/// Device time as the view prints it.
std::string t_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", t);
  return buf;
}

/// 12 s locked, then spin-up and 18 s turning (≈ 160 kB), played ≈ 6× real time (2× under
/// ThreadSanitizer, where rimuctl watch would not keep up: paced()).
const std::string& watch_stream() { return sim_stream({"duration_s=30", "platform.locked_s=12"}); }
constexpr double watch_rate = paced(32000.0);

/// rimud on a StreamServer, increment mode, a status every 0.1 s.
struct Rig {
  TempDir dir;
  StreamServer server{watch_stream(), watch_rate};
  std::unique_ptr<Daemon> daemon;

  Rig() {
    nlohmann::json cfg = live_config(server.port(), free_udp_port());
    cfg["rm"]["mode"] = "increment";
    cfg["publish"]["status_period_s"] = 0.1;
    daemon = std::make_unique<Daemon>(dir, cfg);
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(daemon->control_port()); }
  bool wait_subscribers(int n) const {
    UdpClient c;
    return wait_until(
        [&] {
          const auto st = c.request(daemon->control_port(), R"({"cmd":"status"})", 200ms);
          return st && (*st)["counters"].value("subscribers", 0) == n;
        },
        5000ms);
  }
  /// Plays the stream once and waits until rimud has published what came of it: the
  /// link_down after the whole stream was read, then 5 more statuses (0.1 s apart) — the
  /// watchers were sent the same messages.
  bool play() {
    UdpClient own;
    if (!own.request(daemon->control_port(), subscribe_request({"event", "status"}))) return false;
    Collector seen(own);
    server.go();
    if (!server.wait_played(60s) || !seen.wait_event("link_down", catch_up)) return false;
    const std::size_t statuses = seen.count("status");
    const bool done = seen.wait_count("status", statuses + 5, catch_up);
    own.send_to(daemon->control_port(), R"({"cmd":"unsubscribe"})");
    return done;
  }
  /// Waits until every watcher has subscribed, plays the stream, then stops them (SIGTERM):
  /// each must exit 0. Call inside ASSERT_NO_FATAL_FAILURE.
  template <class... Watcher>
  void play_to(Watcher&... watchers) {
    ASSERT_TRUE(wait_subscribers(static_cast<int>(sizeof...(Watcher)))) << daemon->log();
    ASSERT_TRUE(play()) << daemon->log();
    (watchers.signal(SIGTERM), ...);
    const auto exits_0 = [](auto& w) { ASSERT_EQ(w.wait(3s), 0); };
    (exits_0(watchers), ...);
  }
};

/// A human status line taken apart.
struct StatusLine {
  std::string t;  ///< as shown ("12.3"); "-" when unknown
  std::string state;
  std::optional<std::array<double, 2>> gyr, acc;
};

/// True when `s` is "HH:MM:SS".
bool is_clock(std::string_view s) {
  if (s.size() != 8 || s[2] != ':' || s[5] != ':') return false;
  for (std::size_t i : {0u, 1u, 3u, 4u, 6u, 7u})
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

/// `line` without the "HH:MM:SS " prefix when it has one, else nullopt.
std::optional<std::string> after_time(const std::string& line) {
  if (line.size() < 9 || !is_clock(std::string_view(line).substr(0, 8)) || line[8] != ' ') {
    return std::nullopt;
  }
  return line.substr(9);
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

bool is_count(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

/// A status line: "HH:MM:SS status  t T s  STATE rev R  period P s  gyr bias X Y °/h  acc
/// bias X Y mg  axial A °/h  frames N bad N[  link down]" (no `drops` since queue_drops left status).
std::optional<StatusLine> parse_status(const std::string& line) {
  const std::optional<std::string> rest = after_time(line);
  if (!rest || rest->rfind("status  t ", 0) != 0) return std::nullopt;
  const std::vector<std::string> w = words(*rest);
  if (w.size() != 27 && w.size() != 29) return std::nullopt;
  const std::vector<std::pair<std::size_t, const char*>> fixed = {
      {0, "status"}, {1, "t"},     {3, "s"},     {5, "rev"},    {7, "period"}, {9, "s"},
      {10, "gyr"},   {11, "bias"}, {14, "°/h"},  {15, "acc"},   {16, "bias"},  {19, "mg"},
      {20, "axial"}, {22, "°/h"},  {23, "frames"}, {25, "bad"}};
  for (const auto& [at, text] : fixed)
    if (w[at] != text) return std::nullopt;
  if (!is_count(w[24]) || !is_count(w[26])) return std::nullopt;
  if (w.size() == 29 && (w[27] != "link" || w[28] != "down")) return std::nullopt;
  StatusLine s;
  s.t = w[2];
  s.state = w[4];
  if (w[12] != "-") s.gyr = std::array<double, 2>{std::stod(w[12]), std::stod(w[13])};
  if (w[17] != "-") s.acc = std::array<double, 2>{std::stod(w[17]), std::stod(w[18])};
  return s;
}

/// The event name of a human event line ("HH:MM:SS event   NAME ..."), or nullopt.
std::optional<std::string> parse_event(const std::string& line) {
  const std::optional<std::string> rest = after_time(line);
  if (!rest || rest->rfind("event   ", 0) != 0) return std::nullopt;
  const std::vector<std::string> w = words(*rest);
  if (w.size() < 2) return std::nullopt;
  return w[1];
}

/// The states in order, repeats collapsed.
std::vector<std::string> state_sequence(const std::vector<StatusLine>& lines) {
  std::vector<std::string> v;
  for (const StatusLine& s : lines)
    if (v.empty() || v.back() != s.state) v.push_back(s.state);
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " → ") + x;
  return s;
}

/// locked, then (spinup), then rotating — and never back to locked.
void expect_locked_then_rotating(const std::vector<std::string>& states) {
  const auto locked = std::find(states.begin(), states.end(), "locked");
  const auto rotating = std::find(states.begin(), states.end(), "rotating");
  ASSERT_NE(locked, states.end()) << joined(states);
  ASSERT_NE(rotating, states.end()) << joined(states);
  EXPECT_LT(locked, rotating) << joined(states);
  for (auto it = locked + 1; it != rotating; ++it) EXPECT_EQ(*it, "spinup") << joined(states);
  EXPECT_EQ(std::find(rotating, states.end(), "locked"), states.end()) << joined(states);
}

/// The statuses of the stream (device time before the last imu: after the stream ends rimud
/// keeps sending statuses with the last t, which the two watchers may not both have seen).
std::map<std::string, std::vector<nlohmann::json>> statuses_by_t(const std::vector<nlohmann::json>& msgs) {
  const std::vector<nlohmann::json> imu = of_type(msgs, "imu");
  const double end = imu.empty() ? 0.0 : imu.back()["t"].get<double>();
  std::map<std::string, std::vector<nlohmann::json>> by_t;
  for (const nlohmann::json& s : of_type(msgs, "status"))
    if (s.contains("t") && s["t"].get<double>() < end) by_t[t_text(s["t"].get<double>())].push_back(s);
  return by_t;
}

/// The human status lines say what the --json watcher's statuses say: the same statuses,
/// state and bias estimates (°/h and mg, as rounded for display).
void expect_statuses_match(const std::vector<StatusLine>& shown, const std::vector<nlohmann::json>& json,
                           bool every_status) {
  const auto by_t = statuses_by_t(json);
  std::map<std::string, std::vector<const StatusLine*>> shown_by_t;
  for (const StatusLine& l : shown)
    if (by_t.count(l.t) != 0) shown_by_t[l.t].push_back(&l);
  if (every_status) {
    EXPECT_EQ(shown_by_t.size(), by_t.size()) << "the view left out statuses";
  }
  std::size_t with_bias = 0;
  for (const auto& [t, lines] : shown_by_t) {
    const std::vector<nlohmann::json>& statuses = by_t.at(t);
    ASSERT_EQ(lines.size(), statuses.size()) << "t " << t;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const StatusLine& l = *lines[i];
      const nlohmann::json& s = statuses[i];
      EXPECT_EQ(l.state, s["state"]) << "t " << t;
      const nlohmann::json bias = s["bias"];
      ASSERT_EQ(l.gyr.has_value(), bias.contains("gyr")) << "t " << t;
      ASSERT_EQ(l.acc.has_value(), bias.contains("acc")) << "t " << t;
      if (!l.gyr) continue;
      ++with_bias;
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_NEAR((*l.gyr)[k], bias["gyr"][k].get<double>() * deg_h, 0.0501) << "t " << t;
        EXPECT_NEAR((*l.acc)[k], bias["acc"][k].get<double>() * mg, 0.00501) << "t " << t;
      }
    }
  }
  EXPECT_GE(with_bias, 2u) << "no bias estimate shown";
}

/// The event names, in order.
std::vector<std::string> event_names(const std::vector<nlohmann::json>& msgs) {
  std::vector<std::string> v;
  for (const nlohmann::json& e : of_type(msgs, "event")) v.push_back(e["event"]);
  return v;
}

/// `shown` is `json`'s events. One watcher may have subscribed a moment after the other (and
/// missed `link_up`) or stopped a moment before it, so the lists are compared where both
/// ran: from the first event both saw, for the length of the shorter rest.
void expect_events_match(const std::vector<std::string>& shown, const std::vector<std::string>& json) {
  ASSERT_FALSE(shown.empty());
  ASSERT_FALSE(json.empty());
  auto a = shown.begin();
  auto b = json.begin();
  if (*a != *b) {
    const auto in_json = std::find(json.begin(), json.end(), *a);
    if (in_json != json.end() && in_json - json.begin() <= 2) {
      b = in_json;
    } else {
      a = std::find(shown.begin(), shown.end(), *b);
      ASSERT_LE(a - shown.begin(), 2) << joined(shown) << " vs " << joined(json);
    }
  }
  const long n = std::min(shown.end() - a, json.end() - b);
  EXPECT_EQ(std::vector<std::string>(a, a + n), std::vector<std::string>(b, b + n))
      << joined(shown) << " vs " << joined(json);
  for (const char* name : {"rotation_started", "rm_active"}) {
    EXPECT_NE(std::find(shown.begin(), shown.end(), name), shown.end()) << name << " not shown: " << joined(shown);
  }
  const auto started = std::find(shown.begin(), shown.end(), "rotation_started");
  EXPECT_LT(started, std::find(shown.begin(), shown.end(), "rm_active"));
}

/// rimuctl with stdout and stderr on a pseudo-terminal of `cols` columns, read on a thread.
class PtyProcess {
 public:
  PtyProcess(const std::vector<std::string>& args, unsigned short cols) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) throw std::runtime_error("no pty");
    std::array<char, 128> name{};
    if (::ptsname_r(master_, name.data(), name.size()) != 0) throw std::runtime_error("no pty name");
    const int slave = ::open(name.data(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (slave < 0) throw std::runtime_error("cannot open the pty");
    termios t{};
    ::tcgetattr(slave, &t);
    ::cfmakeraw(&t);  // what the program writes arrives unchanged (no \n → \r\n)
    ::tcsetattr(slave, TCSANOW, &t);
    const winsize ws{24, cols, 0, 0};
    ::ioctl(slave, TIOCSWINSZ, &ws);
    pid_ = spawn(bin("rimuctl"), args, slave);
    ::close(slave);
    reader_ = std::thread([this] {
      std::array<char, 4096> buf{};
      for (;;) {
        const ssize_t n = ::read(master_, buf.data(), buf.size());
        if (n > 0) {
          std::lock_guard<std::mutex> lock(mu_);
          out_.append(buf.data(), static_cast<std::size_t>(n));
        } else if (n < 0 && errno == EINTR) {
          continue;
        } else {
          break;  // EIO: every slave descriptor closed (the program exited)
        }
      }
    });
  }
  ~PtyProcess() {
    if (pid_ > 0 && !exit_code_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    if (reader_.joinable()) reader_.join();
    if (master_ >= 0) ::close(master_);
  }
  PtyProcess(const PtyProcess&) = delete;
  PtyProcess& operator=(const PtyProcess&) = delete;

  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits for the exit (and the last output): the exit code, nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    wait_until(
        [&] {
          int st = 0;
          if (::waitpid(pid_, &st, WNOHANG) == pid_) exit_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
          return exit_code_.has_value();
        },
        timeout);
    if (exit_code_ && reader_.joinable()) reader_.join();
    return exit_code_;
  }
  std::string output() const {
    std::lock_guard<std::mutex> lock(mu_);
    return out_;
  }

 private:
  int master_ = -1;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::thread reader_;
  mutable std::mutex mu_;
  std::string out_;
};

/// Terminal output taken apart: the permanent lines (what stays on the screen) and every
/// drawing of the live line (each overwritten by the next).
struct Screen {
  std::vector<std::string> lines;
  std::vector<std::string> live;
  bool live_ended = false;  ///< the output ended with the live line and a newline
};

Screen parse_screen(const std::string& out) {
  static const std::string erase = "\r\033[K";
  Screen s;
  std::size_t at = 0;
  while (at < out.size()) {
    const std::size_t nl = out.find('\n', at);
    const std::string chunk = out.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    // The segments between erasures: all but the last were live drawings; the last is a
    // permanent line when the chunk ended with '\n', else the live line still showing.
    std::vector<std::string> segs;
    std::size_t p = 0;
    for (;;) {
      const std::size_t e = chunk.find(erase, p);
      segs.push_back(chunk.substr(p, e == std::string::npos ? std::string::npos : e - p));
      if (e == std::string::npos) break;
      p = e + erase.size();
    }
    for (std::size_t i = 0; i + 1 < segs.size(); ++i)
      if (!segs[i].empty()) s.live.push_back(segs[i]);
    if (nl != std::string::npos) {
      if (!segs.back().empty()) s.lines.push_back(segs.back());
    } else if (!segs.back().empty()) {
      s.live.push_back(segs.back());
    }
    if (nl == std::string::npos) break;
    at = nl + 1;
  }
  // On exit the live line showing is ended with '\n' (it stays on the screen, last).
  if (!s.lines.empty() && s.lines.back().find(" live    ") == 8) {
    s.live.push_back(s.lines.back());
    s.lines.pop_back();
    s.live_ended = true;
  }
  return s;
}

TEST(LiveWatch, PlainLinesOutsideATerminalSayWhatRimudPublished) {
  Rig rig;
  ASSERT_TRUE(rig.daemon->wait_ready(5s)) << rig.daemon->log();
  BackgroundProcess json(bin("rimuctl"), {"watch", "--daemon", rig.address(), "--json"}, rig.dir.file("json.out"));
  BackgroundProcess human(bin("rimuctl"), {"watch", "--daemon", rig.address()}, rig.dir.file("human.out"));
  ASSERT_NO_FATAL_FAILURE(rig.play_to(human, json));
  const std::string out = read_file(rig.dir.file("human.out"));
  const std::vector<nlohmann::json> msgs = json_lines(read_file(rig.dir.file("json.out")));

  std::vector<StatusLine> statuses;
  std::vector<std::string> events;
  std::size_t imu_lines = 0;
  for (const std::string& l : nonempty_lines(out)) {
    EXPECT_EQ(l.find_first_of("\r\033{"), std::string::npos) << "not a plain line: " << l;
    const auto rest = after_time(l);
    ASSERT_TRUE(rest) << "no time prefix: " << l;
    if (rest->rfind("status ", 0) == 0) {
      const auto s = parse_status(l);
      ASSERT_TRUE(s) << "status line not in the view's layout: " << l;
      statuses.push_back(*s);
    } else if (rest->rfind("event ", 0) == 0) {
      const auto e = parse_event(l);
      ASSERT_TRUE(e) << l;
      events.push_back(*e);
    } else if (rest->rfind("imu ", 0) == 0) {
      ++imu_lines;
      EXPECT_NE(l.find(" m/s²  gyr "), std::string::npos) << l;
    } else {
      ADD_FAILURE() << "unexpected line: " << l;
    }
  }
  expect_locked_then_rotating(state_sequence(statuses));
  expect_statuses_match(statuses, msgs, /*every_status=*/true);
  expect_events_match(events, event_names(msgs));
  const std::size_t imu = of_type(msgs, "imu").size();
  EXPECT_GE(imu, 20u);
  EXPECT_GE(imu_lines, 1u);
  EXPECT_LT(imu_lines, imu / 2) << "imu is not summarised";
}

TEST(LiveWatch, OnATerminalOneLiveLineUnderPermanentLines) {
  Rig rig;
  ASSERT_TRUE(rig.daemon->wait_ready(5s)) << rig.daemon->log();
  constexpr unsigned short cols = 80;
  BackgroundProcess json(bin("rimuctl"), {"watch", "--daemon", rig.address(), "--json"}, rig.dir.file("json.out"));
  PtyProcess tty({"watch", "--daemon", rig.address()}, cols);
  ASSERT_NO_FATAL_FAILURE(rig.play_to(tty, json));
  const std::string out = tty.output();
  const std::vector<nlohmann::json> msgs = json_lines(read_file(rig.dir.file("json.out")));
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back(), '\n') << "the live line was not ended on exit";
  EXPECT_NE(out.find("\r\033[K"), std::string::npos) << "no line refreshed in place";

  const Screen screen = parse_screen(out);
  ASSERT_GE(screen.live.size(), 5u) << out;
  EXPECT_TRUE(screen.live_ended) << "the last live line was not left on the screen";
  bool live_rotating = false;
  for (const std::string& l : screen.live) {
    EXPECT_LE(columns(l), cols - 1u) << "the live line is wider than the terminal: " << l;
    const auto rest = after_time(l);
    ASSERT_TRUE(rest) << l;
    EXPECT_EQ(rest->rfind("live    imu ", 0), 0u) << l;
    live_rotating = live_rotating || l.find(" rotating ") != std::string::npos;
  }
  EXPECT_TRUE(live_rotating) << "the live line never showed the rotating state";

  std::vector<StatusLine> statuses;
  std::vector<std::string> events;
  for (const std::string& l : screen.lines) {
    EXPECT_EQ(l.find_first_of("\r\033"), std::string::npos) << l;
    if (const auto s = parse_status(l)) {
      statuses.push_back(*s);
    } else if (const auto e = parse_event(l)) {
      events.push_back(*e);
    } else {
      ADD_FAILURE() << "unexpected permanent line: " << l;
    }
  }
  // Permanent status lines: on each change of state, else one per 10 s of device time.
  expect_locked_then_rotating(state_sequence(statuses));
  for (std::size_t i = 1; i < statuses.size(); ++i) {
    const StatusLine& a = statuses[i - 1];
    const StatusLine& b = statuses[i];
    if (a.state == b.state && a.t != "-" && b.t != "-") {
      EXPECT_GE(std::stod(b.t) - std::stod(a.t), 9.9) << "a permanent status line without a reason at t " << b.t;
    }
  }
  EXPECT_LT(statuses.size(), of_type(msgs, "status").size() / 2) << "every status was printed permanently";
  expect_statuses_match(statuses, msgs, /*every_status=*/false);
  expect_events_match(events, event_names(msgs));
}

TEST(LiveWatch, LinesOptionKeepsPlainLinesOnATerminal) {
  Rig rig;
  ASSERT_TRUE(rig.daemon->wait_ready(5s)) << rig.daemon->log();
  PtyProcess tty({"watch", "--daemon", rig.address(), "--lines", "--streams", "status,event"}, 80);
  ASSERT_NO_FATAL_FAILURE(rig.play_to(tty));
  const std::string out = tty.output();
  EXPECT_EQ(out.find_first_of("\r\033"), std::string::npos) << "control characters with --lines";
  std::vector<StatusLine> statuses;
  for (const std::string& l : nonempty_lines(out)) {
    EXPECT_EQ(l.find(" imu "), std::string::npos) << "imu not subscribed: " << l;
    if (const auto s = parse_status(l)) statuses.push_back(*s);
  }
  expect_locked_then_rotating(state_sequence(statuses));
}

/// An imu_raw summary line taken apart: "HH:MM:SS imu_raw seq S  t T s  acc X Y Z m/s²  gyr
/// X Y Z °/s  sensor frame[  (N raw[, R/s], M missing)]".
struct RawLine {
  std::uint64_t seq = 0;
  std::array<double, 3> acc{}, gyr{};
  std::optional<std::size_t> count;
  std::optional<std::uint64_t> missing;
};

std::optional<RawLine> parse_raw(const std::string& line) {
  const std::optional<std::string> rest = after_time(line);
  if (!rest || rest->rfind("imu_raw seq ", 0) != 0) return std::nullopt;
  const std::vector<std::string> w = words(*rest);
  if (w.size() < 17) return std::nullopt;
  const std::vector<std::pair<std::size_t, const char*>> fixed = {
      {0, "imu_raw"}, {1, "seq"}, {3, "t"}, {5, "s"}, {6, "acc"}, {10, "m/s²"}, {11, "gyr"}, {15, "°/s"},
      {16, "sensor"}, {17, "frame"}};
  for (const auto& [at, text] : fixed)
    if (at >= w.size() || w[at] != text) return std::nullopt;
  if (!is_count(w[2])) return std::nullopt;
  RawLine r;
  r.seq = std::stoull(w[2]);
  for (std::size_t k = 0; k < 3; ++k) {
    r.acc[k] = std::stod(w[7 + k]);
    r.gyr[k] = std::stod(w[12 + k]);
  }
  if (w.size() == 18) return r;
  // "(N raw, R/s, M missing)" or "(N raw, M missing)"
  if (w.size() != 22 && w.size() != 23) return std::nullopt;
  if (w[18].front() != '(' || !is_count(w[18].substr(1)) || w[19].rfind("raw", 0) != 0 || w.back() != "missing)") {
    return std::nullopt;
  }
  r.count = std::stoull(w[18].substr(1));
  const std::string& m = w[w.size() - 2];
  if (!is_count(m)) return std::nullopt;
  r.missing = std::stoull(m);
  return r;
}

TEST(LiveWatch, ImuRawIsSummarisedWithItsSeqAndValuesAsReported) {
  Rig rig;
  ASSERT_TRUE(rig.daemon->wait_ready(5s)) << rig.daemon->log();
  BackgroundProcess json(bin("rimuctl"), {"watch", "--daemon", rig.address(), "--json", "--streams", "imu_raw"},
                         rig.dir.file("json.out"));
  BackgroundProcess human(bin("rimuctl"), {"watch", "--daemon", rig.address(), "--streams", "imu_raw,event"},
                          rig.dir.file("human.out"));
  ASSERT_NO_FATAL_FAILURE(rig.play_to(human, json));
  const std::vector<nlohmann::json> msgs = json_lines(read_file(rig.dir.file("json.out")));
  const std::vector<nlohmann::json> raw = of_type(msgs, "imu_raw");
  ASSERT_GT(raw.size(), 1000u) << "one imu_raw a device sample";
  EXPECT_TRUE(of_type(msgs, "imu").empty()) << "imu not subscribed";
  std::map<std::uint64_t, const nlohmann::json*> by_seq;
  for (const nlohmann::json& m : raw) by_seq[m["seq"].get<std::uint64_t>()] = &m;

  std::vector<RawLine> lines;
  std::size_t events = 0;
  for (const std::string& l : nonempty_lines(read_file(rig.dir.file("human.out")))) {
    EXPECT_EQ(l.find_first_of("\r\033{"), std::string::npos) << "not a plain line: " << l;
    const auto rest = after_time(l);
    ASSERT_TRUE(rest) << "no time prefix: " << l;
    if (rest->rfind("imu_raw ", 0) == 0) {
      const auto r = parse_raw(l);
      ASSERT_TRUE(r) << "imu_raw line not in the view's layout: " << l;
      lines.push_back(*r);
    } else if (parse_event(l)) {
      ++events;
    } else {
      ADD_FAILURE() << "unexpected line (only imu_raw and event subscribed): " << l;
    }
  }
  EXPECT_GE(events, 2u);
  ASSERT_GE(lines.size(), 1u) << "no imu_raw line";
  EXPECT_LT(lines.size(), raw.size() / 100) << "imu_raw is not summarised";
  EXPECT_FALSE(lines.front().count) << "the first line shows one sample";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const RawLine& l = lines[i];
    const auto it = by_seq.find(l.seq);
    if (it == by_seq.end()) continue;  // after the --json watcher stopped
    const nlohmann::json& m = *it->second;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(l.acc[k], m["acc"][k].get<double>(), 0.000501) << "seq " << l.seq;
      EXPECT_NEAR(l.gyr[k], m["gyr"][k].get<double>() * rad_to_deg, 0.0000501) << "seq " << l.seq;
    }
    if (i == 0) continue;
    // The count since the line before is the samples between the two (none missing on loopback).
    ASSERT_TRUE(l.count && l.missing) << "seq " << l.seq;
    EXPECT_EQ(*l.missing, 0u);
    EXPECT_EQ(*l.count, l.seq - lines[i - 1].seq) << "seq " << l.seq;
  }
}

TEST(LiveWatch, OnATerminalTheLiveLineShowsTheImuRawRate) {
  Rig rig;
  ASSERT_TRUE(rig.daemon->wait_ready(5s)) << rig.daemon->log();
  PtyProcess tty({"watch", "--daemon", rig.address(), "--streams", "imu,imu_raw,status"}, 120);
  ASSERT_NO_FATAL_FAILURE(rig.play_to(tty));
  const Screen screen = parse_screen(tty.output());
  ASSERT_FALSE(screen.live.empty());
  bool rate = false;
  for (const std::string& l : screen.live) {
    const auto rest = after_time(l);
    ASSERT_TRUE(rest) << l;
    EXPECT_EQ(rest->rfind("live    imu ", 0), 0u) << l;
    const std::size_t at = l.find("  raw ");
    ASSERT_NE(at, std::string::npos) << "no imu_raw rate on the live line: " << l;
    const std::vector<std::string> w = words(l.substr(at));
    ASSERT_GE(w.size(), 2u) << l;
    EXPECT_EQ(w[1].substr(w[1].size() - 2), "/s") << l;
    EXPECT_EQ(l.find("missing"), std::string::npos) << l;
    rate = rate || is_count(w[1].substr(0, w[1].size() - 2));
  }
  EXPECT_TRUE(rate) << "the imu_raw rate was never shown";
  for (const std::string& l : screen.lines) {
    EXPECT_EQ(l.find("imu_raw"), std::string::npos) << "imu_raw lines on a terminal: " << l;
  }
}

TEST(LiveWatch, LinesIsAnOptionOfWatchOnly) {
  const ProcessResult help = run_process(bin("rimuctl"), {"watch", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--lines"), std::string::npos) << help.out;
  EXPECT_EQ(run_process(bin("rimuctl"), {"watch", "--lines", "--bogus"}).exit_code, 64);
}

}  // namespace
}  // namespace rimu::test
