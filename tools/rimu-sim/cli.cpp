#include "tools/rimu-sim/cli.hpp"

#include <charconv>
#include <cmath>

#include "drivers/xbus/messages.hpp"

namespace rimu::sim {

const char* usage() {
  return "usage: rimu-sim [--config FILE] [--set KEY=VALUE ...] [--seed N] --out FILE [--truth FILE]\n"
         "       rimu-sim [...] (--pty PATH | --tcp HOST:PORT) [--speed X] [--loop] [--baud N]\n"
         "                [--wake-window S] [--port-file FILE] [--truth FILE] [--play FILE]\n"
         "       rimu-sim [--config FILE] [--set KEY=VALUE ...] --print-config\n"
         "Writes a simulated rotating MTi-1's Xbus stream (with bridge ReedEdge frames) as fast as\n"
         "possible. FILE '-' is stdout. KEY is a dotted config path, e.g. platform.rate_dps=100.\n"
         "--pty links PATH to a pseudo-terminal, --tcp listens (port 0: any free port, see\n"
         "--port-file); both play the stream in real time (X times faster with --speed) and\n"
         "answer the MTi-1 configuration protocol. SIGTERM/SIGINT stop them (exit 0).\n"
         "Exit: 0 ok, 64 bad command line, 66 config unreadable, 71 pty/socket cannot be set up,\n"
         "73 output not writable, 74 write error, 78 bad config.\n";
}

std::optional<CommandLine> parse_command_line(const std::vector<std::string>& args, std::string& error) {
  CommandLine cl;
  std::string live_only;  // the last option that needs --pty or --tcp
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* name) -> std::optional<std::string> {
      if (i + 1 >= args.size()) {
        error = std::string(name) + " needs a value";
        return std::nullopt;
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cl.help = true;
    } else if (a == "--version") {
      cl.version = true;
    } else if (a == "--print-config") {
      cl.print_config = true;
    } else if (a == "--config") {
      auto v = value("--config");
      if (!v) return std::nullopt;
      cl.config = *v;
    } else if (a == "--set") {
      auto v = value("--set");
      if (!v) return std::nullopt;
      cl.sets.push_back(*v);
    } else if (a == "--out") {
      auto v = value("--out");
      if (!v) return std::nullopt;
      cl.out = *v;
    } else if (a == "--truth") {
      auto v = value("--truth");
      if (!v) return std::nullopt;
      cl.truth = *v;
    } else if (a == "--seed") {
      auto v = value("--seed");
      if (!v) return std::nullopt;
      std::uint64_t n = 0;
      const auto r = std::from_chars(v->data(), v->data() + v->size(), n);
      if (r.ec != std::errc() || r.ptr != v->data() + v->size()) {
        error = "--seed expects an unsigned integer, got \"" + *v + "\"";
        return std::nullopt;
      }
      cl.seed = n;
    } else if (a == "--pty") {
      auto v = value("--pty");
      if (!v) return std::nullopt;
      cl.pty = *v;
    } else if (a == "--tcp") {
      auto v = value("--tcp");
      if (!v) return std::nullopt;
      cl.tcp = *v;
    } else if (a == "--port-file") {
      auto v = value("--port-file");
      if (!v) return std::nullopt;
      cl.port_file = *v;
    } else if (a == "--play") {  // a recorded stream instead of the simulation
      auto v = value("--play");
      if (!v) return std::nullopt;
      cl.play = *v;
      live_only = a;
    } else if (a == "--loop") {
      cl.loop = true;
      live_only = a;
    } else if (a == "--speed") {
      auto v = value("--speed");
      if (!v) return std::nullopt;
      double x = 0.0;
      const auto r = std::from_chars(v->data(), v->data() + v->size(), x);
      if (r.ec != std::errc() || r.ptr != v->data() + v->size() || !std::isfinite(x) || x <= 0.0) {
        error = "--speed expects a positive number, got \"" + *v + "\"";
        return std::nullopt;
      }
      cl.speed = x;
      live_only = a;
    } else if (a == "--wake-window") {
      auto v = value("--wake-window");
      if (!v) return std::nullopt;
      double x = 0.0;
      const auto r = std::from_chars(v->data(), v->data() + v->size(), x);
      if (r.ec != std::errc() || r.ptr != v->data() + v->size() || !std::isfinite(x) || x < 0.0 || x > 3600.0) {
        error = "--wake-window expects seconds between 0 and 3600, got \"" + *v + "\"";
        return std::nullopt;
      }
      cl.wake_window_s = x;
      live_only = a;
    } else if (a == "--baud") {
      auto v = value("--baud");
      if (!v) return std::nullopt;
      std::uint32_t b = 0;
      const auto r = std::from_chars(v->data(), v->data() + v->size(), b);
      if (r.ec != std::errc() || r.ptr != v->data() + v->size() || !xbus::baud_code_of_rate(b)) {
        error = "--baud expects a baud rate of the MTi baud table (e.g. 115200, 921600), got \"" + *v + "\"";
        return std::nullopt;
      }
      cl.baud = b;
      live_only = a;
    } else {
      error = "unknown argument \"" + a + "\"";
      return std::nullopt;
    }
  }
  const int outputs = (cl.out ? 1 : 0) + (cl.pty ? 1 : 0) + (cl.tcp ? 1 : 0);
  if (!cl.help && !cl.version && !cl.print_config && outputs == 0) {
    error = "--out FILE is required";
    return std::nullopt;
  }
  if (outputs > 1) {
    error = "choose one of --out, --pty and --tcp";
    return std::nullopt;
  }
  if (!live_only.empty() && !cl.live()) {
    error = live_only + " needs --pty or --tcp";
    return std::nullopt;
  }
  if (cl.port_file && !cl.tcp) {
    error = "--port-file needs --tcp";
    return std::nullopt;
  }
  if (cl.loop && cl.truth) {
    error = "--loop cannot be combined with --truth";
    return std::nullopt;
  }
  if (cl.out && cl.truth && *cl.out == "-" && *cl.truth == "-") {
    error = "--out and --truth cannot both be stdout";
    return std::nullopt;
  }
  return cl;
}

}  // namespace rimu::sim
