// rimuctl — the rimu client: watch, status, decode, eval, plot (INTERFACES.md).
#include <cstdio>
#include <cstring>
#include <string>

#include "tools/rimuctl/commands.hpp"

namespace {

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rimuctl <command> [options]\n"
               "commands:\n"
               "  watch [--daemon HOST:PORT] [--streams imu,status,event] [--json] [--count N] [--lines]\n"
               "                   subscribe to rimud and print what it publishes\n"
               "  status [--daemon HOST:PORT]\n"
               "                   one status of rimud, pretty-printed\n"
               "  decode IN        every Xbus message of a byte stream as one JSON line\n"
               "  eval --jsonl FILE (--truth FILE | --static) [--at 300] [--from S]\n"
               "       [--baseline FILE] [--plot OUT.png] [--json]\n"
               "                   the Eq. (3) error table of a run\n"
               "  calibration show|reset [--state DIR]\n"
               "                   the saved installation constants (calibration.json)\n"
               "  --version        print the version\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 64;
  }
  const std::string cmd = argv[1];
  const rimu::ctl::Args args(argv + 2, argv + argc);
  if (cmd == "--version") {
    std::printf("rimuctl %s\n", RIMU_VERSION);
    return 0;
  }
  if (cmd == "--help" || cmd == "-h") {
    usage(stdout);
    return 0;
  }
  if (cmd == "watch") return rimu::ctl::run_watch(args);
  if (cmd == "status") return rimu::ctl::run_status(args);
  if (cmd == "decode") return rimu::ctl::run_decode(args);
  if (cmd == "eval") return rimu::ctl::run_eval(args);
  if (cmd == "calibration") return rimu::ctl::run_calibration(args);
  std::fprintf(stderr, "rimuctl: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return 64;
}
