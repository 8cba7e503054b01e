#include "tools/rimu-sim/cli.hpp"

#include "daemon/exit_status.hpp"
#include "drivers/xbus/messages.hpp"
#include "config/cli_app.hpp"
#include "tools/cli/number_option.hpp"

namespace rimu::sim {
namespace {

constexpr const char* description =
    "rimu-sim: a simulated rotating MTi-1 (reed switch and bridge included).\n"
    "  rimu-sim [--config FILE] [--randomize SEED] [--set KEY=VALUE ...] [--seed N] --out FILE\n"
    "           [--truth FILE]\n"
    "  rimu-sim [...] (--pty PATH | --tcp HOST:PORT) [--speed X] [--loop] [--baud N]\n"
    "           [--wake-window S] [--port-file FILE] [--truth FILE] [--play FILE]\n"
    "           [--write-log FILE]\n"
    "  rimu-sim [--config FILE] [--randomize SEED] [--set KEY=VALUE ...] --print-config\n"
    "Writes the Xbus stream (with bridge ReedEdge frames) as fast as possible. FILE '-' is\n"
    "stdout. --pty links PATH to a pseudo-terminal, --tcp listens (port 0: any free port, see\n"
    "--port-file); both play the stream in real time (X times faster with --speed) and answer\n"
    "the MTi-1 configuration protocol. SIGTERM/SIGINT stop them (exit 0).";

constexpr const char* footer =
    "Exit: 0 ok, 64 bad command line, 66 config unreadable, 71 pty/socket cannot be set up,\n"
    "73 output not writable, 74 write error, 78 bad config.";

/// A text option whose value goes to an optional.
CLI::Option* add_text(CLI::App& app, const std::string& name, std::optional<std::string>& target,
                      const std::string& type, const std::string& help) {
  return app.add_option_function<std::string>(name, [&target](const std::string& v) { target = v; }, help)
      ->type_name(type);
}

/// --baud: a rate of the MTi baud table.
CLI::Validator baud_table() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto b = cli::to_integer<std::uint32_t>(text);
        if (b && xbus::baud_code_of_rate(*b)) return {};
        return "expects a baud rate of the MTi baud table (e.g. 115200, 921600), got \"" + text + "\"";
      },
      "");
}

void add_stream_options(CLI::App& app, CommandLine& cl) {
  add_text(app, "--config", cl.config, "FILE", "JSON config (// comments allowed); absent keys keep their defaults");
  app.add_option("--set", cl.sets, "override one config key by its dotted path, after the file (repeatable),\n"
                                   "e.g. platform.rate_dps=100; VALUE is JSON if it parses, else a string")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  cli::add_integer<std::uint64_t>(app, "--seed", cl.seed, 0, std::numeric_limits<std::uint64_t>::max(),
                                  "override the config's seed (the run is deterministic for a given seed)");
  cli::add_integer<std::uint64_t>(app, "--randomize", cl.randomize, 0, std::numeric_limits<std::uint64_t>::max(),
                                  "draw every imperfection of the sensor and its installation for SEED\n"
                                  "(after --config, before --set; see --print-config for the values)")
      ->type_name("SEED");
  app.add_flag("--print-config", cl.print_config, "print the effective config (defaults filled in) and exit");
  add_text(app, "--truth", cl.truth, "FILE", "write the truth as JSON lines: a header with every parameter,\n"
                                             "then per sample and per reed closure");
}

void add_output_options(CLI::App& app, CommandLine& cl) {
  auto* out = add_text(app, "--out", cl.out, "FILE", "write the whole stream as fast as possible ('-': stdout)");
  auto* pty = add_text(app, "--pty", cl.pty, "PATH", "play in real time on a pseudo-terminal linked at PATH");
  auto* tcp = add_text(app, "--tcp", cl.tcp, "HOST:PORT", "play in real time to one TCP client at a time\n"
                                                          "([::1]:4001 for IPv6; port 0: any free port)");
  out->excludes(pty)->excludes(tcp);
  pty->excludes(tcp);
  add_text(app, "--port-file", cl.port_file, "FILE", "with --tcp: write the bound port to FILE once listening")
      ->needs(tcp);
}

void add_live_options(CLI::App& app, CommandLine& cl) {
  cli::add_number(app, "--speed", cl.speed, cli::positive, "with --pty/--tcp: play X times faster than real time (default 1)");
  app.add_flag("--loop", cl.loop, "with --pty/--tcp: start the stream again at its end")
      ->excludes(app.get_option("--truth"));
  cli::add_integer<std::uint32_t>(app, "--baud", cl.baud, 0, std::numeric_limits<std::uint32_t>::max(),
                                  "with --pty/--tcp: the emulated device's line rate at start (default 115200)")
      ->check(baud_table());
  cli::add_number(app, "--wake-window", cl.wake_window_s, {0.0, 3600.0, false, "seconds between 0 and 3600"},
                  "with --pty/--tcp: how long after power-on the device waits for WakeUpAck\n"
                  "(default 0.5)")
      ->type_name("S");
  add_text(app, "--play", cl.play, "FILE", "with --pty/--tcp: play a recorded Xbus stream (rimu-sim --out, a rimud\n"
                                           "recording) in real time instead of the simulation")
      ->excludes(app.get_option("--loop"))
      ->excludes(app.get_option("--truth"));
  add_text(app, "--write-log", cl.write_log, "FILE", "with --pty/--tcp: per stream frame written, a line with its\n"
                                                     "sample time, byte offset and the write's monotonic and\n"
                                                     "real time in ns (for latency measurements)")
      ->excludes(app.get_option("--play"));
}

/// The rules between options that CLI11's excludes/needs cannot say; throws what is wrong.
void check_combination(const CLI::App& app, const CommandLine& cl) {
  if (!cl.print_config && !cl.out && !cl.live())
    throw CLI::ValidationError("--out FILE is required (or --pty PATH, --tcp HOST:PORT)");
  if (!cl.live())
    for (const char* flag : {"--speed", "--loop", "--baud", "--wake-window", "--play", "--write-log"})
      if (app.count(flag) > 0) throw CLI::ValidationError(flag, "needs --pty or --tcp");
  if (cl.out && cl.truth && *cl.out == "-" && *cl.truth == "-")
    throw CLI::ValidationError("--out and --truth cannot both be stdout");
}

}  // namespace

std::optional<CommandLine> parse_command_line(int argc, const char* const* argv, int& exit_status) {
  CommandLine cl;
  CLI::App app(description, "rimu-sim");
  cli::configure(app);
  app.set_version_flag("--version", std::string("rimu-sim ") + RIMU_VERSION, "print the version");
  app.footer(footer);
  add_stream_options(app, cl);
  add_output_options(app, cl);
  add_live_options(app, cl);
  app.callback([&] { check_combination(app, cl); });
  if (const std::optional<int> status = cli::parse(app, argc, argv)) {
    exit_status = *status;
    return std::nullopt;
  }
  exit_status = EX_OK;
  return cl;
}

}  // namespace rimu::sim
