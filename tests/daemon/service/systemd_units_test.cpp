// The shipped systemd units pass `systemd-analyze verify` with no complaint about them,
// and the udev rules carry what docs/hardware.md promises.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSystemdDir = fs::path(RIMU_SOURCE_DIR) / "systemd";

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The program systemd-analyze, or "" when it is not installed.
std::string find_systemd_analyze() {
  for (const char* candidate : {"/usr/bin/systemd-analyze", "/bin/systemd-analyze"}) {
    if (::access(candidate, X_OK) == 0) return candidate;
  }
  return {};
}

/// Runs a shell command; returns its exit status and combined output.
std::pair<int, std::string> run(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// A copy of the unit in a temp dir, saved as `name`; if its ExecStart program is not
/// installed here, the copy points at the built rimud or, failing that, /bin/true.
class UnitCopy {
 public:
  UnitCopy(const fs::path& unit, const std::string& name) {
    std::string tmpl = (fs::temp_directory_path() / "rimu-units-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
    dir_ = tmpl;
    std::string text = read_file(unit);
    const std::string installed = "/usr/bin/rimud";
    if (::access(installed.c_str(), X_OK) != 0) {
      const std::string built = std::string(RIMU_BIN_DIR) + "/rimud";
      const std::string stand_in = ::access(built.c_str(), X_OK) == 0 ? built : "/bin/true";
      for (std::size_t at = text.find(installed); at != std::string::npos; at = text.find(installed, at)) {
        text.replace(at, installed.size(), stand_in);
        at += stand_in.size();
      }
    }
    path_ = dir_ / name;
    std::ofstream(path_) << text;
  }
  ~UnitCopy() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path dir_;
  fs::path path_;
};

/// Output lines that mention our unit (every warning about a unit names its file).
std::vector<std::string> lines_about(const std::string& output, const std::string& needle) {
  std::vector<std::string> hits;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) hits.push_back(line);
  }
  return hits;
}

void verify(const fs::path& unit, const std::string& name) {
  const std::string analyze = find_systemd_analyze();
  if (analyze.empty()) GTEST_SKIP() << "systemd-analyze is not installed (Debian package: systemd)";
  UnitCopy copy(unit, name);
  const auto [status, output] = run(analyze + " verify '" + copy.path().string() + "'");
  EXPECT_EQ(status, 0) << output;
  const auto complaints = lines_about(output, name);
  EXPECT_TRUE(complaints.empty()) << output;
  const auto about_rimud = lines_about(output, "rimud");
  EXPECT_TRUE(about_rimud.empty()) << output;
}

TEST(SystemdUnits, RimudServiceVerifies) { verify(kSystemdDir / "rimud.service", "rimud.service"); }

TEST(SystemdUnits, TemplateVerifiesAsTemplateAndAsAnInstance) {
  verify(kSystemdDir / "rimud@.service", "rimud@.service");
  verify(kSystemdDir / "rimud@.service", "rimud@platform2.service");
}

TEST(SystemdUnits, VerifyWouldCatchAMistake) {
  // The check above is only worth something if verify complains about a bad key.
  const std::string analyze = find_systemd_analyze();
  if (analyze.empty()) GTEST_SKIP() << "systemd-analyze is not installed (Debian package: systemd)";
  UnitCopy copy(kSystemdDir / "rimud.service", "rimud.service");
  std::ofstream(copy.path(), std::ios::app) << "WatchdogSecs=10\n";
  const auto [status, output] = run(analyze + " verify '" + copy.path().string() + "'");
  (void)status;
  EXPECT_FALSE(lines_about(output, "rimud.service").empty()) << output;
}

TEST(SystemdUnits, CarryTheRequiredSettings) {
  for (const char* name : {"rimud.service", "rimud@.service"}) {
    const std::string unit = read_file(kSystemdDir / name);
    for (const char* setting :
         {"Type=notify\n", "NotifyAccess=main\n", "WatchdogSec=10\n", "Restart=on-failure\n",
          "ConfigurationDirectory=rimu\n", "ExecReload=/bin/kill -HUP $MAINPID\n", "SupplementaryGroups=dialout\n",
          "ProtectSystem=strict\n", "PrivateTmp=yes\n", "NoNewPrivileges=yes\n",
          "RestrictAddressFamilies=AF_UNIX AF_INET AF_INET6 AF_BLUETOOTH AF_NETLINK\n", "IPAddressDeny=any\n",
          "IPAddressAllow=localhost\n", "DevicePolicy=closed\n", "DeviceAllow=char-ttyUSB rw\n",
          "DeviceAllow=char-ttyACM rw\n", "DeviceAllow=char-rfcomm rw\n", "DeviceAllow=char-gpiochip rw\n",
          "LimitRTPRIO=", "LimitMEMLOCK=", "StateDirectory=rimu"}) {
      EXPECT_NE(unit.find(setting), std::string::npos) << name << " lacks " << setting;
    }
    EXPECT_EQ(unit.find("RestrictRealtime"), std::string::npos) << name;
  }
  EXPECT_NE(read_file(kSystemdDir / "rimud.service").find("ExecStart=/usr/bin/rimud --config /etc/rimu/rimud.json\n"),
            std::string::npos);
  EXPECT_NE(read_file(kSystemdDir / "rimud@.service").find("ExecStart=/usr/bin/rimud --config /etc/rimu/%i.json\n"),
            std::string::npos);
}

TEST(UdevRules, MatchTheDevKitAndSetLatencyGroupModeSymlinkAndTag) {
  const std::string rules = read_file(kSystemdDir / "60-rimu.rules");
  std::vector<std::string> active;
  std::istringstream in(rules);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') active.push_back(line);
  }
  ASSERT_EQ(active.size(), 2u) << rules;
  const std::string& tty = active[0];
  for (const char* token : {"SUBSYSTEM==\"tty\"", "ATTRS{idVendor}==\"2639\"", "ATTRS{idProduct}==\"0300\"",
                            "GROUP=\"dialout\"", "MODE=\"0660\"", "SYMLINK+=\"rimu-mti%n\"", "TAG+=\"systemd\""}) {
    EXPECT_NE(tty.find(token), std::string::npos) << token;
  }
  const std::string& latency = active[1];
  for (const char* token : {"SUBSYSTEM==\"usb-serial\"", "DRIVERS==\"ftdi_sio\"", "ATTR{latency_timer}=\"1\""}) {
    EXPECT_NE(latency.find(token), std::string::npos) << token;
  }
  // Every active rule is a comma-separated list of KEY op "value" pairs.
  for (const std::string& rule : active) {
    std::size_t quotes = 0;
    for (char c : rule) quotes += c == '"';
    EXPECT_EQ(quotes % 2, 0u) << rule;
  }
}

}  // namespace
