// rimuctl's and rimu-sim's command lines through the real binaries (INTERFACES.md: "Command-
// line errors (unknown flag, bad value) exit 64 and name the flag; --help exits 0"): the help
// of every (sub)command is generated from its options and lists each of them; an unknown
// flag, a bad value or a bad combination exits 64 and names the flag on stderr.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

using Words = std::vector<std::string>;

/// A command line: the program and its arguments.
struct Call {
  std::string program;
  Words args;
};

std::string show(const Call& c) {
  std::string s = c.program;
  for (const std::string& a : c.args) s += " '" + a + "'";
  return s;
}

ProcessResult run(const Call& c) { return run_process(bin(c.program), c.args); }

Words with(Words args, const Words& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// The words of a help text: runs of letters, digits, '-', '_' and '.', so that "--json"
/// is not found inside "--jsonl" nor "show" missed in "{show,reset}".
std::set<std::string> words_of(const std::string& text) {
  std::set<std::string> out;
  std::string w;
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') {
      w += c;
    } else if (!w.empty()) {
      out.insert(w);
      w.clear();
    }
  }
  if (!w.empty()) out.insert(w);
  return out;
}

struct HelpCase {
  Call command;  // without --help
  Words mentions;  // every flag, positional and subcommand it has
};

const std::vector<HelpCase> help_cases = {
    {{"rimuctl", {}}, {"--help", "--version", "watch", "status", "decode", "eval", "calibration", "export"}},
    {{"rimuctl", {"watch"}}, {"--help", "--daemon", "--streams", "imu_raw", "--json", "--count", "--lines"}},
    {{"rimuctl", {"status"}}, {"--help", "--daemon"}},
    {{"rimuctl", {"decode"}}, {"--help", "IN"}},
    {{"rimuctl", {"eval"}},
     {"--help", "--jsonl", "--truth", "--static", "--at", "--from", "--after-motion", "--baseline", "--plot",
      "--json", "--gyro-noise", "--acc-noise"}},
    {{"rimuctl", {"calibration"}}, {"--help", "ACTION", "show", "reset", "--state", "--magnets"}},
    {{"rimuctl", {"export"}},
     {"--help", "IN.jsonl", "--format", "kf-gins", "csv", "--frame", "--time-offset", "--from", "--to", "--rm-only",
      "--frd", "--strict"}},
    {{"rimud", {}}, {"--help", "--version", "--config", "--replay", "--jsonl", "--state", "--raw", "--check-config"}},
    {{"rimu-sim", {}},
     {"--help", "--version", "--config", "--set", "--seed", "--randomize", "--out", "--truth", "--print-config", "--pty", "--tcp",
      "--port-file", "--speed", "--loop", "--baud", "--wake-window", "--play"}},
};

TEST(CliHelp, EveryCommandsHelpExits0AndListsItsOptions) {
  for (const HelpCase& h : help_cases) {
    for (const char* flag : {"--help", "-h"}) {
      const Call c{h.command.program, with(h.command.args, {flag})};
      SCOPED_TRACE(show(c));
      const ProcessResult r = run(c);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(r.err, "");
      const std::set<std::string> words = words_of(r.out);
      for (const std::string& m : h.mentions) EXPECT_TRUE(words.count(m)) << m << " missing in:\n" << r.out;
    }
  }
}

TEST(CliHelp, VersionExits0) {
  for (const char* program : {"rimuctl", "rimu-sim"}) {
    const ProcessResult r = run_process(bin(program), {"--version"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, std::string(program) + " " + RIMU_VERSION + "\n");
  }
}

/// A command line that must fail with 64, and the words its stderr must hold.
struct UsageCase {
  Call command;
  Words names;
};

void expect_usage_error(const UsageCase& u) {
  SCOPED_TRACE(show(u.command));
  const ProcessResult r = run(u.command);
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_EQ(r.out, "");
  for (const std::string& n : u.names) EXPECT_NE(r.err.find(n), std::string::npos) << n << " not named in: " << r.err;
}

// The smallest complete command lines, so that only the flag under test is wrong.
const Words eval_ok = {"eval", "--jsonl", "run.jsonl", "--static"};
const Words sim_ok = {"--out", "/dev/null"};
const Words export_ok = {"export", "run.jsonl", "--format", "kf-gins"};

TEST(CliErrors, UnknownFlagExits64AndNamesIt) {
  const std::vector<UsageCase> cases = {
      {{"rimuctl", {"--frobnicate"}}, {"--frobnicate"}},
      {{"rimuctl", {"watch", "--frobnicate"}}, {"--frobnicate", "rimuctl watch"}},
      {{"rimuctl", {"watch", "--lines", "--bogus"}}, {"--bogus"}},
      {{"rimuctl", {"status", "--frobnicate"}}, {"--frobnicate", "rimuctl status"}},
      {{"rimuctl", {"decode", "in.xbus", "--frobnicate"}}, {"--frobnicate", "rimuctl decode"}},
      {{"rimuctl", {"decode", "--frobnicate"}}, {"--frobnicate"}},
      {{"rimuctl", with(eval_ok, {"--frobnicate"})}, {"--frobnicate", "rimuctl eval"}},
      {{"rimuctl", {"calibration", "show", "--frobnicate"}}, {"--frobnicate", "rimuctl calibration"}},
      {{"rimu-sim", with(sim_ok, {"--frobnicate"})}, {"--frobnicate", "rimu-sim"}},
      {{"rimud", {"--config", "c.json", "--frobnicate"}}, {"--frobnicate", "rimud"}},
      {{"rimud", {"--replay"}}, {"--replay"}},
      {{"rimuctl", {"frobnicate"}}, {"frobnicate"}},  // an unknown command
  };
  for (const UsageCase& u : cases) expect_usage_error(u);
}

TEST(CliErrors, BadValueExits64AndNamesTheFlag) {
  const std::vector<UsageCase> cases = {
      {{"rimuctl", with(eval_ok, {"--at", "abc"})}, {"--at", "abc"}},
      {{"rimuctl", with(eval_ok, {"--at", "0"})}, {"--at"}},
      {{"rimuctl", with(eval_ok, {"--at", "300s"})}, {"--at"}},
      {{"rimuctl", with(eval_ok, {"--from", "-1"})}, {"--from"}},
      {{"rimuctl", with(eval_ok, {"--after-motion", "soon"})}, {"--after-motion"}},
      {{"rimuctl", with(eval_ok, {"--gyro-noise", "nan"})}, {"--gyro-noise"}},
      {{"rimuctl", with(eval_ok, {"--acc-noise", "-1e-3"})}, {"--acc-noise"}},
      {{"rimuctl", with(eval_ok, {"--at"})}, {"--at"}},  // no value
      {{"rimuctl", {"watch", "--count", "-3"}}, {"--count", "-3"}},
      {{"rimuctl", {"watch", "--count", "0"}}, {"--count"}},
      {{"rimuctl", {"watch", "--count", "0x10"}}, {"--count"}},
      {{"rimuctl", {"watch", "--streams", "imu,gps"}}, {"--streams"}},
      {{"rimuctl", {"watch", "--streams", "raw"}}, {"--streams", "imu_raw"}},
      {{"rimuctl", {"watch", "--streams", "imu,"}}, {"--streams", "imu,"}},
      {{"rimuctl", {"watch", "--streams", ",imu"}}, {"--streams"}},
      {{"rimuctl", {"watch", "--streams", "imu,,status"}}, {"--streams"}},
      {{"rimuctl", {"watch", "--daemon"}}, {"--daemon"}},
      {{"rimuctl", {"status", "--daemon", "nonsense"}}, {"--daemon"}},
      {{"rimuctl", {"calibration", "show", "--magnets", "17"}}, {"--magnets"}},
      {{"rimuctl", {"calibration", "show", "--magnets", "four"}}, {"--magnets"}},
      {{"rimuctl", {"calibration", "frob"}}, {"ACTION", "frob"}},
      {{"rimuctl", with(export_ok, {"--format", "ob-gins"})}, {"--format", "ob-gins"}},
      {{"rimuctl", with(export_ok, {"--frame", "fru"})}, {"--frame", "left-handed"}},
      {{"rimuctl", with(export_ok, {"--frame", "up"})}, {"--frame"}},
      {{"rimuctl", with(export_ok, {"--time-offset", "18s"})}, {"--time-offset"}},
      {{"rimuctl", with(export_ok, {"--from", "soon"})}, {"--from"}},
      {{"rimuctl", with(export_ok, {"--to", "inf"})}, {"--to"}},
      {{"rimu-sim", with(sim_ok, {"--seed", "-1"})}, {"--seed"}},
      {{"rimu-sim", with(sim_ok, {"--seed", "12x"})}, {"--seed"}},
      {{"rimu-sim", with(sim_ok, {"--randomize", "x"})}, {"--randomize"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--speed", "0"}}, {"--speed"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--speed", "fast"}}, {"--speed"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--baud", "12345"}}, {"--baud", "12345"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--wake-window", "4000"}}, {"--wake-window"}},
      {{"rimu-sim", {"--out"}}, {"--out"}},
  };
  for (const UsageCase& u : cases) expect_usage_error(u);
}

TEST(CliErrors, MissingOrConflictingOptionsExit64AndNameThem) {
  const std::vector<UsageCase> cases = {
      {{"rimuctl", {}}, {"subcommand"}},
      {{"rimuctl", {"eval", "--static"}}, {"--jsonl"}},
      {{"rimuctl", {"export", "run.jsonl"}}, {"--format"}},
      {{"rimuctl", {"export", "--format", "csv"}}, {"IN"}},
      {{"rimuctl", with(export_ok, {"--frd"})}, {"--frd", "csv"}},
      {{"rimuctl", with(export_ok, {"--from", "3", "--to", "2"})}, {"--from", "--to"}},
      {{"rimuctl", {"eval", "--jsonl", "run.jsonl"}}, {"--truth", "--static"}},
      {{"rimuctl", with(eval_ok, {"--truth", "t.jsonl"})}, {"--truth", "--static"}},
      {{"rimuctl", with(eval_ok, {"--after-motion", "5"})}, {"--after-motion", "--truth"}},
      {{"rimuctl", {"eval", "--jsonl", "r", "--truth", "t", "--from", "1", "--after-motion", "1"}},
       {"--from", "--after-motion"}},
      {{"rimuctl", {"decode"}}, {"IN"}},
      {{"rimuctl", {"decode", "a.xbus", "b.xbus"}}, {"b.xbus"}},
      {{"rimuctl", {"calibration"}}, {"ACTION"}},
      {{"rimud", {"--config", "c.json", "--raw"}}, {"--raw", "--replay"}},
      {{"rimud", {"--config", "c.json", "--jsonl", "out.jsonl"}}, {"--jsonl", "--replay"}},
      {{"rimud", {"--state", "d"}}, {"--state", "--replay"}},
      {{"rimud", {"--check-config", "c.json", "--replay", "-"}}, {"--check-config"}},
      {{"rimud", {}}, {"--config"}},
      {{"rimu-sim", {}}, {"--out"}},
      {{"rimu-sim", with(sim_ok, {"--speed", "2"})}, {"--speed", "--pty"}},
      {{"rimu-sim", with(sim_ok, {"--loop"})}, {"--loop"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--tcp", "127.0.0.1:0"}}, {"--pty", "--tcp"}},
      {{"rimu-sim", with(sim_ok, {"--port-file", "p"})}, {"--port-file", "--tcp"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--loop", "--truth", "t"}}, {"--loop", "--truth"}},
      {{"rimu-sim", {"--out", "-", "--truth", "-"}}, {"--out", "--truth"}},
      {{"rimu-sim", with(sim_ok, {"--play", "rec.bin"})}, {"--play", "--pty"}},
      {{"rimu-sim", {"--pty", "/tmp/x", "--play", "rec.bin", "--truth", "t"}}, {"--play", "--truth"}},
  };
  for (const UsageCase& u : cases) expect_usage_error(u);
}

TEST(CliOptions, RepeatedOptionKeepsTheLastAndSetsAccumulate) {
  const ProcessResult r = run_process(bin("rimu-sim"), {"--set", "duration_s=5", "--set", "seed=7", "--seed", "1",
                                                        "--seed", "9", "--print-config"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"duration_s\": 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"seed\": 9"), std::string::npos) << r.out;
  // A second --set value is not swallowed as another KEY=VALUE.
  expect_usage_error({{"rimu-sim", {"--set", "duration_s=5", "seed=7", "--print-config"}}, {"seed=7"}});
}

// A --set that is not KEY=VALUE is a command-line mistake (64, the help named); one whose
// path runs through a number is a config error naming the pointer (78).
TEST(CliErrors, BadSetSaysWhatIsWrong) {
  const ProcessResult usage = run_process(bin("rimu-sim"), {"--set", "duration_s", "--print-config"});
  EXPECT_EQ(usage.exit_code, 64) << usage.err;
  EXPECT_EQ(usage.err, "rimu-sim: --set expects KEY=VALUE, got \"duration_s\"\n(see rimu-sim --help)\n");
  const ProcessResult config = run_process(bin("rimu-sim"), {"--set", "duration_s.x=1", "--print-config"});
  EXPECT_EQ(config.exit_code, 78) << config.err;
  EXPECT_EQ(config.err.rfind("rimu-sim: /duration_s: cannot set \"x\" inside a number (", 0), 0u) << config.err;
}

}  // namespace
}  // namespace rimu::test
