// rimud's command line and config errors through the real binary: every bad config exits
// 78 and names the JSON pointer; usage errors exit 64; a missing input exits 66.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/free_port.hpp"
#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

TEST(RimudCli, Version) {
  const ProcessResult r = run_process(bin("rimud"), {"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("rimud "), std::string::npos);
}

TEST(RimudCli, BadCommandLineIs64) {
  EXPECT_EQ(run_process(bin("rimud"), {"--frobnicate"}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimud"), {"--replay"}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimud"), {}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimud"), {"--jsonl", "x"}).exit_code, 64);
}

TEST(RimudCli, MissingInputIs66) {
  TempDir d;
  const ProcessResult r = run_process(bin("rimud"), {"--replay", d.file("nope.bin")});
  EXPECT_EQ(r.exit_code, 66);
  EXPECT_NE(r.err.find("nope.bin"), std::string::npos) << r.err;
  EXPECT_EQ(run_process(bin("rimud"), {"--check-config", d.file("nope.json")}).exit_code, 66);
}

TEST(RimudCli, CheckConfigPrintsTheEffectiveConfig) {
  TempDir d;
  write(d.file("c.json"), "// comment\n{\"rm\": {\"mode\": \"paper\"}}\n");
  const ProcessResult r = run_process(bin("rimud"), {"--check-config", d.file("c.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rm"]["mode"], "paper");
  EXPECT_EQ(j["rm"]["points"], 4);
  EXPECT_EQ(j["publish"]["control"], "127.0.0.1:47830");
  EXPECT_EQ(j["reed"]["bridge_mid"], 241);
  EXPECT_EQ(j["device"]["inertial"], "rates");
  EXPECT_EQ(j["sensor"]["sampling"], "mean");  // the MTi-1 as it samples
  EXPECT_EQ(j["sensor"]["deltav_frame"], "end");
  EXPECT_EQ(j["site"]["height_m"], 0.0);
  // increments: DeltaQ/DeltaV are their own kind of sample, whatever sensor.sampling says
  write(d.file("inc.json"), "{\"device\": {\"inertial\": \"increments\"}}\n");
  const ProcessResult inc = run_process(bin("rimud"), {"--check-config", d.file("inc.json")});
  ASSERT_EQ(inc.exit_code, 0) << inc.err;
  const nlohmann::json k = nlohmann::json::parse(inc.out);
  EXPECT_EQ(k["device"]["inertial"], "increments");
  EXPECT_EQ(k["sensor"]["sampling"], "mean");
}

struct Bad {
  const char* text;
  const char* pointer;
};

TEST(RimudCli, BadConfigsExit78WithThePointer) {
  const Bad bad[] = {
      {R"({"rm":{"mode":"fast"}})", "/rm/mode"},
      {R"({"rm":{"points":3}})", "/rm/points"},
      {R"({"rm":{"bias":1}})", "/rm/bias"},
      {R"({"rm":{"axial_calibration":"on"}})", "/rm/axial_calibration"},
      {R"({"rm":{"magnet_calibration":null}})", "/rm/magnet_calibration"},
      {R"({"reed":{"magnets":0}})", "/reed/magnets"},
      {R"({"reed":{"index":"late"}})", "/reed/index"},
      {R"({"reed":{"source":"psychic"}})", "/reed/source"},
      {R"({"reed":{"bridge_mid":300}})", "/reed/bridge_mid"},
      {R"({"reed":{"gpio":{"line":"7"}}})", "/reed/gpio/line"},
      {R"({"site":{"latitude_deg":-95}})", "/site/latitude_deg"},
      {R"({"device":{"transport":"carrier-pigeon"}})", "/device/transport"},
      {R"({"device":{"serial":{"baud":"fast"}}})", "/device/serial/baud"},
      {R"({"device":{"tcp":{"port":0}}})", "/device/tcp/port"},
      {R"({"publish":{"max_subscribers":"many"}})", "/publish/max_subscribers"},
      {R"({"publish":{"status_period_s":0}})", "/publish/status_period_s"},
      {R"({"record":{"rotate_mb":-1}})", "/record/rotate_mb"},
      {R"({"log":{"level":"shout"}})", "/log/level"},
      {R"({"unknown_section":{}})", "/unknown_section"},
      {R"([1,2,3])", ""},
  };
  TempDir d;
  int i = 0;
  for (const Bad& b : bad) {
    const std::string path = d.file("bad" + std::to_string(i++) + ".json");
    write(path, b.text);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--check-config", path}, {"--config", path, "--replay", "-"}, {"--config", path}}) {
      const ProcessResult r = run_process(bin("rimud"), args);
      EXPECT_EQ(r.exit_code, 78) << b.text << "\n" << r.err;
      if (*b.pointer) {
        EXPECT_NE(r.err.find(b.pointer), std::string::npos) << b.text << "\n" << r.err;
      }
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line, please: " << r.err;
    }
  }
  // A syntax error says where.
  write(d.file("syntax.json"), "{\n\"rm\": {\"mode\": }\n}");
  const ProcessResult r = run_process(bin("rimud"), {"--check-config", d.file("syntax.json")});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("syntax.json:2"), std::string::npos) << r.err;
}

/// The config every start below builds on: a link nobody answers (a TCP port nobody
/// listens on, one attempt) and a control port of its own. A start that accepted a config
/// meant to be bad therefore ends soon (69, 71) instead of running, and the test fails.
nlohmann::json harmless_base() {
  return nlohmann::json::parse(R"({
    "device": {"transport": "tcp", "tcp": {"host": "127.0.0.1", "port": 1}, "retries": 1,
               "backoff_initial_s": 0.01, "backoff_max_s": 0.01},
    "publish": {"control": "127.0.0.1:47999"}
  })");
}

/// `rimud --check-config F` and `rimud --config F` (a start) on the same file: both exit 78
/// with the same one-line message, naming `pointer`. Returns the check's result.
ProcessResult expect_both_reject(const std::string& path, const std::string& pointer, const std::string& what) {
  const ProcessResult check = run_process(bin("rimud"), {"--check-config", path});
  const ProcessResult start = run_process(bin("rimud"), {"--config", path});
  EXPECT_EQ(check.exit_code, 78) << what << "\n" << check.err;
  EXPECT_EQ(start.exit_code, 78) << what << "\n" << start.err;
  EXPECT_NE(check.err.find(pointer + ": "), std::string::npos) << what << "\n" << check.err;
  EXPECT_EQ(check.err, start.err) << what;
  EXPECT_EQ(check.err.find('\n'), check.err.size() - 1) << "one line, please: " << check.err;
  return check;
}

struct StartCheck {
  const char* patch;    ///< merged into harmless_base()
  const char* pointer;  ///< the key the message names
  const char* reason;   ///< a part of the message
};

// Every error a start reports without the world (binding, opening the device, resolving
// names): --check-config reports it too, with the same message (INTERFACES.md "Further
// contract"). The first six were found by a start only (issue 10).
TEST(RimudCli, CheckConfigRejectsWhatAStartRejects) {
  const StartCheck cases[] = {
      {R"({"publish":{"control":"nowhere"}})", "/publish/control", "expected HOST:PORT"},
      {R"({"publish":{"control":"localhost:99999"}})", "/publish/control", "port must be 1-65535"},
      {R"({"publish":{"control":"300.1.1.1:47830"}})", "/publish/control", "not an IPv4 address"},
      {R"({"publish":{"destinations":["nowhere"]}})", "/publish/destinations/0", "expected HOST:PORT"},
      {R"({"publish":{"destinations":["127.0.0.1:9","239.1.2.3:0"]}})", "/publish/destinations/1",
       "port must be 1-65535"},
      {R"({"publish":{"allow":["/99"]}})", "/publish/allow/0", "not an IP address"},
      {R"({"publish":{"control":""}})", "/publish/control", "must be HOST:PORT"},
      {R"({"publish":{"control":"::1:47830"}})", "/publish/control", "needs brackets"},
      {R"({"publish":{"control":"[nowhere]:47830"}})", "/publish/control", "not an IP address"},
      // Checked even with usb_hotplug off (a start used to warn and watch nothing).
      {R"({"device":{"usb_id":"2639-0300"}})", "/device/usb_id", "no ':' (expected VID:PID in hex, like 2639:0300)"},
      {R"({"device":{"usb_id":"2639:03000"}})", "/device/usb_id", "product part is not 1-4 hex digits"},
      {R"({"publish":{"allow":["10.0.0.0/33"]}})", "/publish/allow/0", "prefix length must be 0-32"},
      {R"({"publish":{"allow":["::/129"]}})", "/publish/allow/0", "prefix length must be 0-128"},
      {R"({"publish":{"destination_streams":["gps"]}})", "/publish/destination_streams/0", "expected one of"},
      {R"({"device":{"output_rate_hz":100.5}})", "/device/output_rate_hz", "whole number of Hz"},
      {R"({"device":{"high_rate":true,"high_rate_hz":500.5}})", "/device/high_rate_hz", "whole number of Hz"},
      {R"({"device":{"set_baud":12345}})", "/device/set_baud", "has no MTi baud code"},
      {R"({"device":{"backoff_initial_s":5,"backoff_max_s":1}})", "/device/backoff_max_s", "must not be below"},
      {R"({"device":{"transport":"serial","serial":{"baud":1234}}})", "/device/serial/baud", "not a rate"},
      {R"({"device":{"transport":"serial","serial":{"path":""}}})", "/device/serial/path", "must not be empty"},
      {R"({"device":{"tcp":{"host":""}}})", "/device/tcp/host", "must not be empty"},
      {R"({"device":{"tcp":{"port":0}}})", "/device/tcp/port", "must be 1..65535"},
      {R"({"device":{"transport":"rfcomm","rfcomm":{"address":"00:11"}}})", "/device/rfcomm/address",
       "bad Bluetooth address"},
      {R"({"device":{"rfcomm":{"channel":31}}})", "/device/rfcomm/channel", "out of range [0, 30]"},
      {R"({"reed":{"magnets":6}})", "/reed/magnets", "multiple of points"},
      {R"({"rm":{"points":3}})", "/rm/points", "expected 1, 2 or 4"},
      {R"({"rm":{"max_sample_rate_hz":10000,"max_rev_period_s":100}})", "/rm/max_rev_period_s", "500000"},
      {R"({"reed":{"modem":{"line":"rts"}}})", "/reed/modem/line", "expected one of cts"},
      {R"({"reed":{"gpio":{"chip":""}}})", "/reed/gpio/chip", "must not be empty"},
      {R"({"realtime":{"cpus":[0.5]}})", "/realtime/cpus/0", "expected unsigned integer"},
  };
  TempDir d;
  int i = 0;
  for (const StartCheck& c : cases) {
    nlohmann::json doc = harmless_base();
    doc.merge_patch(nlohmann::json::parse(c.patch));
    const std::string path = d.file("start" + std::to_string(i++) + ".json");
    write(path, doc.dump());
    const ProcessResult check = expect_both_reject(path, c.pointer, c.patch);
    EXPECT_NE(check.err.find(c.reason), std::string::npos) << c.patch << "\n" << check.err;
  }
}

/// Every leaf of the effective config, as JSON pointers.
void leaves(const nlohmann::json& j, const std::string& at, std::vector<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) leaves(it.value(), at + "/" + it.key(), out);
  } else if (!j.is_object()) {
    out.push_back(at);
  }
}

// Every key --check-config prints, given a value of the wrong type: the check and a start
// both exit 78 naming it. The walk comes from the printed config, so a key added to the
// schema is walked without editing this test.
TEST(RimudCli, EveryKeyOfTheSchemaIsCheckedByBoth) {
  TempDir d;
  write(d.file("empty.json"), "{}");
  const ProcessResult r = run_process(bin("rimud"), {"--check-config", d.file("empty.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json effective = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  leaves(effective, "", keys);
  // Keys printed only when set, with a value of their type.
  const nlohmann::json optional = {{"/site/latitude_deg", 45.0}, {"/site/axis_azimuth_deg", 0.0}, {"/state/directory", "/x"}};
  for (auto it = optional.begin(); it != optional.end(); ++it)
    if (!effective.contains(nlohmann::json::json_pointer(it.key()))) keys.push_back(it.key());
  EXPECT_GE(keys.size(), 60u);
  int i = 0;
  for (const std::string& key : keys) {
    const nlohmann::json::json_pointer ptr(key);
    const nlohmann::json& v = effective.contains(ptr) ? effective[ptr] : optional[key];
    // A value of another type: a string for numbers, booleans and arrays, a number for strings.
    const nlohmann::json wrong = v.is_string() ? nlohmann::json(7) : nlohmann::json("7");
    nlohmann::json doc = harmless_base();
    doc[ptr] = wrong;
    const std::string path = d.file("key" + std::to_string(i++) + ".json");
    write(path, doc.dump());
    expect_both_reject(path, key, key);
  }
}

}  // namespace
}  // namespace rimu::test
