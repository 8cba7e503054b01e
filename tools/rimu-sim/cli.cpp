#include "tools/rimu-sim/cli.hpp"

#include <charconv>

namespace rimu::sim {

const char* usage() {
  return "usage: rimu-sim [--config FILE] [--set KEY=VALUE ...] [--seed N] --out FILE [--truth FILE]\n"
         "       rimu-sim [--config FILE] [--set KEY=VALUE ...] --print-config\n"
         "Writes a simulated rotating MTi-1's Xbus stream (with bridge ReedEdge frames) as fast as\n"
         "possible. FILE '-' is stdout. KEY is a dotted config path, e.g. platform.rate_dps=100.\n"
         "Exit: 0 ok, 64 bad command line, 66 config unreadable, 73 output not writable,\n"
         "74 write error, 78 bad config.\n";
}

std::optional<CommandLine> parse_command_line(const std::vector<std::string>& args, std::string& error) {
  CommandLine cl;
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
    } else if (a == "--pty" || a == "--tcp" || a == "--speed") {
      error = a + " is not supported by this build of rimu-sim yet (file output only)";
      return std::nullopt;
    } else {
      error = "unknown argument \"" + a + "\"";
      return std::nullopt;
    }
  }
  if (!cl.help && !cl.version && !cl.print_config && !cl.out) {
    error = "--out FILE is required";
    return std::nullopt;
  }
  if (cl.out && cl.truth && *cl.out == "-" && *cl.truth == "-") {
    error = "--out and --truth cannot both be stdout";
    return std::nullopt;
  }
  return cl;
}

}  // namespace rimu::sim
