// rimud — the rimu daemon (INTERFACES.md "rimud").
//   rimud --config FILE                          run as a service (foreground)
//   rimud --config FILE --replay IN [--jsonl OUT] [--raw] offline replay of an Xbus byte stream
//                                                (--raw: every device sample as imu_raw too)
//   rimud --check-config FILE                    validate, print the effective config
//   rimud --version
// The command line is CLI11's, set up as rimuctl's and rimu-sim's are (config/cli_app: help
// from the option definitions; --help / --version exit 0, a bad command line 64 naming the
// flag).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sys/stat.h>
#include <optional>
#include <string>

#include "config/cli_app.hpp"
#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "daemon/live.hpp"
#include "daemon/message_format.hpp"
#include "daemon/exit_status.hpp"
#include "daemon/replay.hpp"

namespace {

struct CommandLine {
  std::optional<std::string> config, replay_in, jsonl_out, check, state_dir;
  bool raw = false;
};

/// Parses the command line into `cl`. nullopt: go on; else the exit status to end with
/// (EX_OK after --help / --version, EX_USAGE after an error, said on stderr).
std::optional<int> parse(int argc, char** argv, CommandLine& cl) {
  CLI::App app("rimud: the rimu daemon (INTERFACES.md \"rimud\")", "rimud");
  rimu::cli::configure(app);
  app.set_version_flag("--version", std::string("rimud ") + RIMU_VERSION + " (protocol " +
                                        std::to_string(rimu::protocol_version) + ")");
  app.footer(
      "usage: rimud --config FILE\n"
      "       rimud [--config FILE] --replay IN [--jsonl OUT] [--state DIR] [--raw]\n"
      "       rimud --check-config FILE\n"
      "       rimud --version");
  CLI::Option* config = app.add_option("--config", cl.config, "the config (JSON, // comments); required to run as a "
                                                              "service, optional with --replay")
                            ->type_name("FILE");
  CLI::Option* replay = app.add_option("--replay", cl.replay_in, "offline: an Xbus byte stream (a file, or - for stdin)")
                            ->type_name("IN");
  CLI::Option* jsonl = app.add_option("--jsonl", cl.jsonl_out, "--replay's JSON lines (a file, or - for stdout: the default)")
                           ->type_name("OUT")
                           ->needs(replay);
  CLI::Option* state = app.add_option("--state", cl.state_dir, "--replay reads and writes calibration.json in DIR "
                                                               "(the service uses state.directory)")
                           ->type_name("DIR")
                           ->needs(replay);
  CLI::Option* raw = app.add_flag("--raw", cl.raw, "--replay also writes every device sample as imu_raw (live: "
                                                    "subscribe to the imu_raw stream)")
                         ->needs(replay);
  CLI::Option* check = app.add_option("--check-config", cl.check, "validate FILE, print the effective config (JSON); "
                                                                  "takes no other option")
                           ->type_name("FILE");
  if (const std::optional<int> done = rimu::cli::parse(app, argc, argv)) return done;
  if (*check && (*config || *replay || *jsonl || *state || *raw)) {
    std::cerr << "rimud: --check-config takes no other option\n(see rimud --help)\n";
    return EX_USAGE;
  }
  if (!cl.check && !cl.replay_in && !cl.config) {
    std::cerr << "rimud: --config FILE is required to run as a service\n(see rimud --help)\n";
    return EX_USAGE;
  }
  return std::nullopt;
}

/// Loads the config or reports why not; returns the exit code on failure (by the error's
/// kind: a file that cannot be read is EX_NOINPUT, anything else EX_CONFIG).
std::optional<rimu::config::DaemonConfig> load(const std::string& path, int& code) {
  try {
    return rimu::config::load_daemon_config_file(path);
  } catch (const rimu::config::ConfigError& e) {
    if (e.kind == rimu::ErrorKind::unreadable) {
      std::fprintf(stderr, "rimud: %s: %s\n", e.what(), std::strerror(ENOENT));
      code = EX_NOINPUT;
    } else {
      std::fprintf(stderr, "rimud: %s: %s\n", path.c_str(), e.what());
      code = EX_CONFIG;
    }
  }
  return std::nullopt;
}

int replay(const CommandLine& cl, const rimu::config::DaemonConfig& cfg) {
  std::FILE* in = stdin;
  if (*cl.replay_in != "-") {
    in = std::fopen(cl.replay_in->c_str(), "rb");
    if (!in) {
      std::fprintf(stderr, "rimud: cannot open %s: %s\n", cl.replay_in->c_str(), std::strerror(errno));
      return EX_NOINPUT;
    }
  }
  std::FILE* out = stdout;
  if (cl.jsonl_out && *cl.jsonl_out != "-") {
    out = std::fopen(cl.jsonl_out->c_str(), "w");
    if (!out) {
      std::fprintf(stderr, "rimud: cannot write %s: %s\n", cl.jsonl_out->c_str(), std::strerror(errno));
      return EX_CANTCREAT;
    }
  }
  rimu::ReplayOptions o;
  o.rm = cfg.rm;
  o.stream = cfg.stream;
  o.status_period_s = cfg.publish.status_period_s;
  o.raw = cl.raw;
  if (cl.state_dir) {
    struct stat sb {};
    if (::stat(cl.state_dir->c_str(), &sb) != 0 || !S_ISDIR(sb.st_mode)) {
      std::fprintf(stderr, "rimud: --state %s: not a directory\n", cl.state_dir->c_str());
      return EX_NOINPUT;
    }
    o.state_dir = *cl.state_dir;
  }
  rimu::replay(in, out, *cl.replay_in, o);
  if (in != stdin) std::fclose(in);
  const bool write_ok = std::fflush(out) == 0 && !std::ferror(out);
  if (out != stdout) std::fclose(out);
  if (!write_ok) {
    std::fprintf(stderr, "rimud: writing the output failed: %s\n", std::strerror(errno));
    return EX_IOERR;
  }
  return EX_OK;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine cl;
  if (const std::optional<int> done = parse(argc, argv, cl)) return *done;

  if (cl.check) {
    int code = 0;
    const auto c = load(*cl.check, code);
    if (!c) return code;
    std::printf("%s\n", rimu::config::daemon_config_to_json(*c).dump(2).c_str());
    return EX_OK;
  }

  rimu::config::DaemonConfig cfg;
  if (cl.config) {
    int code = 0;
    const auto c = load(*cl.config, code);
    if (!c) return code;
    cfg = *c;
  }
  if (cl.replay_in) return replay(cl, cfg);
  return rimu::run_live(cfg, *cl.config);
}
