// rimuctl watch [--daemon HOST:PORT] [--streams imu,status,event,imu_raw] [--json] [--count N] [--lines]:
// subscribe and print live — a compact human view by default (watch_view.hpp: a live line
// refreshed in place on a terminal, plain lines otherwise or with --lines), the raw JSON
// lines with --json. The lease is renewed before it runs out; SIGINT/SIGTERM (or N
// messages) unsubscribe and exit.
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/stream_names.hpp"
#include "daemon/exit_status.hpp"
#include "daemon/publish/host_port.hpp"
#include "tools/cli/number_option.hpp"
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

std::optional<std::vector<std::string>> parse_streams(const std::string& text) {
  // Every item between commas must be a stream: "imu," and ",imu" are refused.
  std::vector<std::string> out;
  for (std::size_t from = 0;;) {
    const std::size_t comma = text.find(',', from);
    const std::string s = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    if (!config::parse_stream(s)) return std::nullopt;
    out.push_back(s);
    if (comma == std::string::npos) return out;
    from = comma + 1;
  }
}

struct WatchOptions {
  std::string daemon = default_daemon;
  std::vector<std::string> streams = config::default_stream_names();
  bool json = false;
  bool lines = false;
  std::optional<unsigned long> count;
};

/// Subscribes and prints until interrupted or o.count messages.
int run_watch(const WatchOptions& o) {
  const std::string subscribe = nlohmann::json{{"cmd", "subscribe"}, {"streams", o.streams}, {"lease_s", lease_s}}.dump();
  const Expected<boost::asio::ip::udp::endpoint> target = publish::resolve_udp_endpoint(o.daemon);
  if (!target) {
    std::fprintf(stderr, "rimuctl watch: --daemon %s\n", target.error().text().c_str());
    return EX_USAGE;
  }
  try {
    DaemonClient client(o.daemon, *target);
    const auto ack = client.request(subscribe, reply_timeout);
    if (!ack) {
      std::fprintf(stderr, "rimuctl watch: %s\n", no_reply_message(client, reply_timeout).c_str());
      return EXIT_FAILURE;
    }
    if (ack->value("type", "") != "ack") {
      std::fprintf(stderr, "rimuctl watch: rimud refused the subscription: %s\n", refusal_text(*ack).c_str());
      return EXIT_FAILURE;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const bool tty = !o.lines && ::isatty(STDOUT_FILENO) == 1;
    int width = 0;
    if (tty) {
      winsize ws{};
      if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0) width = ws.ws_col;
    }
    const bool raw = std::find(o.streams.begin(), o.streams.end(), "imu_raw") != o.streams.end();
    WatchView view(stdout, tty, width, raw);
    unsigned long seen = 0;
    auto last_renewal = Clock::now();
    while (!interrupted && (!o.count || seen < *o.count)) {
      if (Clock::now() - last_renewal >= renew_every) {
        client.send(subscribe);
        last_renewal = Clock::now();
      }
      const auto d = client.receive(200ms);
      if (!d) continue;
      const nlohmann::json m = nlohmann::json::parse(*d, nullptr, false);
      if (m.is_discarded() || !m.is_object()) continue;
      if (client.take_challenge(m)) {  // a new cookie (rimud's changes every 30 s): renew with it now
        client.send(subscribe);
        last_renewal = Clock::now();
        continue;
      }
      const std::string type = m.value("type", "");
      if (type == "ack" || type == "error") continue;  // replies to renewals
      ++seen;
      if (o.json) {
        std::fwrite(d->data(), 1, d->size(), stdout);
        std::fputc('\n', stdout);
        std::fflush(stdout);
      } else {
        view.show(m, Clock::now());
      }
    }
    view.finish();
    client.request(R"({"cmd":"unsubscribe"})", 300ms);
    return EX_OK;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rimuctl watch: %s\n", e.what());
    return EXIT_FAILURE;
  }
}

/// --streams: a comma list of the stream names (config/stream_names.hpp).
CLI::Validator stream_list() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return parse_streams(text) ? ""
                                   : "takes a comma list of " + config::stream_name_list() + ", got \"" + text + "\"";
      },
      "");
}

/// "imu,status,event" (the default set) or "imu,status,event,imu_raw" (every stream).
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

Command add_watch(CLI::App& app) {
  auto* sub = app.add_subcommand("watch", "subscribe to rimud and print what it publishes");
  sub->footer("Subscribes to rimud and prints what it publishes. On a terminal: a live line refreshed\n"
              "in place (state, device time, revolution, period, bias estimates, imu rate) under\n"
              "permanent lines for events, state changes and a status every 10 s of device time.\n"
              "Otherwise, or with --lines: one line per status and per event, imu summarised to one\n"
              "line per 5 s. imu_raw (every device sample, sensor frame; only when named in --streams)\n"
              "is summarised like imu, with its rate and the samples missing by seq; on a terminal\n"
              "its rate is on the live line. Ctrl-C unsubscribes and exits.");
  auto o = std::make_shared<WatchOptions>();
  sub->add_option("--daemon", o->daemon, std::string("rimud's control address (default ") + default_daemon + ")")
      ->type_name("HOST:PORT");
  sub->add_option_function<std::string>(
         "--streams", [o](const std::string& text) { o->streams = *parse_streams(text); },
         "the streams to subscribe to: " + config::stream_name_list() + " (default " +
             joined(config::default_stream_names()) + ")")
      ->type_name(joined({config::stream_names.begin(), config::stream_names.end()}))
      ->check(stream_list());
  sub->add_flag("--json", o->json, "print every message as it came, one JSON object a line");
  cli::add_integer<unsigned long>(*sub, "--count", o->count, 1, std::numeric_limits<unsigned long>::max(),
                                  "exit after N messages");
  sub->add_flag("--lines", o->lines, "plain lines even on a terminal (no live line)");
  return {sub, [o] { return run_watch(*o); }};
}

}  // namespace rimu::ctl
