// rimuctl watch [--daemon HOST:PORT] [--streams imu,status,event] [--json] [--count N] [--lines]:
// subscribe and print live — a compact human view by default (watch_view.hpp: a live line
// refreshed in place on a terminal, plain lines otherwise or with --lines), the raw JSON
// lines with --json. The lease is renewed before it runs out; SIGINT/SIGTERM (or N
// messages) unsubscribe and exit.
#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/daemon_client.hpp"
#include "tools/rimuctl/watch_view.hpp"

namespace rimu::ctl {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr double lease_s = 10.0;
constexpr auto renew_every = 3s;        // well inside the lease, so a lost renewal does not matter
constexpr auto reply_timeout = 2000ms;

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_signal(int) { interrupted = 1; }

void watch_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rimuctl watch [--daemon HOST:PORT] [--streams imu,status,event] [--json] [--count N]\n"
               "                     [--lines]\n"
               "  subscribes to rimud (default %s) and prints what it publishes. On a terminal:\n"
               "  a live line refreshed in place (state, device time, revolution, period, bias\n"
               "  estimates, imu rate) under permanent lines for events, state changes and a\n"
               "  status every 10 s of device time. Otherwise, or with --lines: one line per\n"
               "  status and per event, imu summarised to one line per 5 s. --json: every\n"
               "  message as it came. --count N exits after N messages; Ctrl-C unsubscribes and exits\n",
               default_daemon);
}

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
  bool lines = false;
  std::optional<unsigned long> count;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      watch_usage(stdout);
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--lines") {
      lines = true;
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
    const bool tty = !lines && ::isatty(STDOUT_FILENO) == 1;
    int width = 0;
    if (tty) {
      winsize ws{};
      if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0) width = ws.ws_col;
    }
    WatchView view(stdout, tty, width);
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
        view.show(m, Clock::now());
      }
    }
    view.finish();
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
