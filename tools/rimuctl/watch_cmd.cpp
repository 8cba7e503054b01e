// rimuctl watch [--daemon HOST:PORT] [--streams imu,status,event] [--json] [--count N]:
// subscribe and print live — a compact human view by default, the raw JSON lines with
// --json. The lease is renewed before it runs out; SIGINT/SIGTERM (or N messages)
// unsubscribe and exit.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/daemon_client.hpp"

namespace rimu::ctl {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr double lease_s = 10.0;
constexpr auto renew_every = 3s;        // well inside the lease, so a lost renewal does not matter
constexpr auto reply_timeout = 2000ms;
constexpr auto imu_line_every = 500ms;  // the human view shows at most 2 imu lines per second
constexpr double rad_to_deg = 180.0 / 3.14159265358979323846;
constexpr double g0 = 9.80665;

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_signal(int) { interrupted = 1; }

void watch_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rimuctl watch [--daemon HOST:PORT] [--streams imu,status,event] [--json] [--count N]\n"
               "  subscribes to rimud (default %s) and prints what it publishes: one line per\n"
               "  status and event, imu summarised to 2 lines/s (--json: every message as it came);\n"
               "  --count N exits after N messages; Ctrl-C unsubscribes and exits\n",
               default_daemon);
}

std::string now_hms() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  return buf;
}

/// A number field as text, or "-" when absent.
std::string num(const nlohmann::json& j, const char* key, const char* format, double scale = 1.0) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return "-";
  return fmt::format(fmt::runtime(format), it->get<double>() * scale);
}

std::string vec(const nlohmann::json& j, const char* key, const char* format, double scale = 1.0) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array()) return "-";
  std::string s;
  for (const nlohmann::json& x : *it) {
    if (!s.empty()) s += ' ';
    s += x.is_number() ? fmt::format(fmt::runtime(format), x.get<double>() * scale) : "?";
  }
  return s;
}

/// The compact human view of the three streams.
class HumanView {
 public:
  void show(const nlohmann::json& m) {
    const std::string type = m.value("type", "");
    if (type == "status") {
      status(m);
    } else if (type == "event") {
      std::printf("%s event   %-22s %s%s\n", now_hms().c_str(), m.value("event", "?").c_str(),
                  m.value("detail", "").c_str(), m.contains("t") ? fmt::format("  (t {})", num(m, "t", "{:.3f}")).c_str() : "");
    } else if (type == "imu") {
      imu(m);
    }
    std::fflush(stdout);
  }

 private:
  void status(const nlohmann::json& s) {
    const nlohmann::json bias = s.value("bias", nlohmann::json::object());
    const nlohmann::json c = s.value("counters", nlohmann::json::object());
    const nlohmann::json link = s.value("link", nlohmann::json::object());
    const auto count = [&](const char* k) { return c.contains(k) ? c[k].dump() : std::string("-"); };
    std::printf(
        "%s status  %-11s rev %-5s period %s s  gyr bias [%s] °/h  acc bias [%s] mg  axial %s °/h  "
        "frames %s bad %s drops %s subs %s  link %s\n",
        now_hms().c_str(), s.value("state", "?").c_str(), s.contains("rev") ? s["rev"].dump().c_str() : "-",
        num(s, "period_s", "{:.3f}").c_str(), vec(bias, "gyr", "{:+.1f}", rad_to_deg * 3600.0).c_str(),
        vec(bias, "acc", "{:+.2f}", 1000.0 / g0).c_str(), num(bias, "axial_bias", "{:+.1f}", rad_to_deg * 3600.0).c_str(),
        count("frames").c_str(), count("bad_checksum").c_str(), count("queue_drops").c_str(), count("subscribers").c_str(),
        link.value("connected", false) ? link.value("transport", "?").c_str() : "down");
  }

  void imu(const nlohmann::json& m) {
    ++imu_since_;
    const auto now = Clock::now();
    if (shown_once_ && now - last_imu_line_ < imu_line_every) return;
    std::printf("%s imu     seq %s t %s dt %s %s rev %s%s  acc [%s] m/s²  gyr [%s] °/s%s\n", now_hms().c_str(),
                m.contains("seq") ? m["seq"].dump().c_str() : "-", num(m, "t", "{:.3f}").c_str(),
                num(m, "dt", "{:.3f}").c_str(), m.value("rm", false) ? "rm" : "pass", m.contains("rev") ? m["rev"].dump().c_str() : "-",
                m.contains("cp") ? (" cp " + m["cp"].dump()).c_str() : "", vec(m, "acc", "{:+.3f}").c_str(),
                vec(m, "gyr", "{:+.3f}", rad_to_deg).c_str(),
                imu_since_ > 1 ? fmt::format("  ({} imu)", imu_since_).c_str() : "");
    imu_since_ = 0;
    last_imu_line_ = now;
    shown_once_ = true;
  }

  Clock::time_point last_imu_line_{};
  std::size_t imu_since_ = 0;
  bool shown_once_ = false;
};

std::optional<std::vector<std::string>> parse_streams(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string s;
  while (std::getline(ss, s, ',')) {
    if (s != "imu" && s != "status" && s != "event") return std::nullopt;
    out.push_back(s);
  }
  if (out.empty()) return std::nullopt;
  return out;
}

}  // namespace

int run_watch(const Args& args) {
  std::string daemon = default_daemon;
  std::vector<std::string> streams = {"imu", "status", "event"};
  bool json = false;
  std::optional<unsigned long> count;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      watch_usage(stdout);
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--daemon" && has_value) {
      daemon = args[++i];
    } else if (a == "--streams" && has_value) {
      const auto s = parse_streams(args[++i]);
      if (!s) {
        std::fprintf(stderr, "rimuctl watch: --streams takes a comma list of imu, status, event\n");
        return 64;
      }
      streams = *s;
    } else if (a == "--count" && has_value) {
      try {
        std::size_t used = 0;
        count = std::stoul(args[++i], &used);
        if (used != args[i].size() || *count == 0) throw std::invalid_argument("count");
      } catch (const std::exception&) {
        std::fprintf(stderr, "rimuctl watch: --count takes a positive integer\n");
        return 64;
      }
    } else {
      std::fprintf(stderr, "rimuctl watch: unexpected argument '%s'\n", a.c_str());
      watch_usage(stderr);
      return 64;
    }
  }
  const std::string subscribe = nlohmann::json{{"cmd", "subscribe"}, {"streams", streams}, {"lease_s", lease_s}}.dump();
  try {
    DaemonClient client(daemon);
    const auto ack = client.request(subscribe, reply_timeout);
    if (!ack) {
      std::fprintf(stderr, "rimuctl watch: %s\n", no_reply_message(client, reply_timeout).c_str());
      return 1;
    }
    if (ack->value("type", "") != "ack") {
      std::fprintf(stderr, "rimuctl watch: rimud refused the subscription: %s %s\n", ack->value("code", "?").c_str(),
                   ack->value("msg", "").c_str());
      return 1;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    HumanView view;
    unsigned long seen = 0;
    auto last_renewal = Clock::now();
    while (!interrupted && (!count || seen < *count)) {
      if (Clock::now() - last_renewal >= renew_every) {
        client.send(subscribe);
        last_renewal = Clock::now();
      }
      const auto d = client.receive(200ms);
      if (!d) continue;
      const nlohmann::json m = nlohmann::json::parse(*d, nullptr, false);
      if (m.is_discarded() || !m.is_object()) continue;
      const std::string type = m.value("type", "");
      if (type == "ack" || type == "error") continue;  // replies to renewals
      ++seen;
      if (json) {
        std::fwrite(d->data(), 1, d->size(), stdout);
        std::fputc('\n', stdout);
        std::fflush(stdout);
      } else {
        view.show(m);
      }
    }
    client.request(R"({"cmd":"unsubscribe"})", 300ms);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rimuctl watch: --daemon %s\n", e.what());
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rimuctl watch: %s\n", e.what());
    return 1;
  }
}

}  // namespace rimu::ctl
