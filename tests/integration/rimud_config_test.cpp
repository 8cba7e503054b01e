// rimud's command line and config errors through the real binary: every bad config exits
// 78 and names the JSON pointer; usage errors exit 64; a missing input exits 66.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/integration/run_process.hpp"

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
         {std::vector<std::string>{"--check-config", path}, {"--config", path, "--replay", "-"}}) {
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

}  // namespace
}  // namespace rimu::test
