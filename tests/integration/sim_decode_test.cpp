// rimu-sim with defaults, then rimuctl decode: zero bad checksums and the frame and edge
// counts the simulator's truth implies (issue 2 "Done means").
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/integration/json_lines.hpp"
#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

TEST(SimDecode, DefaultStreamDecodesCleanly) {
  TempDir dir;
  const ProcessResult sim =
      run_process(bin("rimu-sim"), {"--out", dir.file("s.bin"), "--truth", dir.file("t.jsonl")});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;

  // What the truth says was sent. Every line is JSON; the 30 000 sample lines are only
  // counted, so they are checked (accept) but not built into values (the test's own
  // parsing of the truth was most of its time under the dev preset's -O0 + ASan).
  std::size_t samples = 0, closures = 0;
  double rate = 0, duration = 0;
  for (const std::string& line : nonempty_lines(read_file(dir.file("t.jsonl")))) {
    if (line.rfind(R"({"type":"sample",)", 0) == 0) {
      ASSERT_TRUE(nlohmann::json::accept(line)) << line;
      ++samples;
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(line);
    const std::string type = j.value("type", "");
    if (type == "header") {
      rate = j["config"]["sensor"]["rate_hz"].get<double>();
      duration = j["config"]["duration_s"].get<double>();
    } else if (type == "sample") {
      ++samples;
    } else if (type == "closure" && !j.value("missed", false)) {
      ++closures;
    }
  }
  ASSERT_GT(rate, 0);
  EXPECT_EQ(samples, static_cast<std::size_t>(duration * rate));

  const ProcessResult dec = run_process(bin("rimuctl"), {"decode", dir.file("s.bin")});
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  const std::vector<nlohmann::json> lines = json_lines(dec.out);
  ASSERT_FALSE(lines.empty());
  std::size_t mtdata2 = 0, edges = 0, closed = 0, other = 0;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    const nlohmann::json& j = lines[i];
    ASSERT_FALSE(j.contains("error")) << j.dump();
    const int mid = j["mid"].get<int>();
    if (mid == 0x36) {
      ++mtdata2;
      ASSERT_TRUE(j["fields"].contains("SampleTimeFine")) << j.dump();
      ASSERT_TRUE(j["fields"].contains("Acceleration")) << j.dump();
      ASSERT_TRUE(j["fields"].contains("RateOfTurn")) << j.dump();
    } else if (mid == 0xF1) {
      ++edges;
      EXPECT_EQ(j["name"], "ReedEdge");
      if (j["fields"]["level"].get<int>() == 1) ++closed;
    } else {
      ++other;
    }
  }
  const nlohmann::json& summary = lines.back()["summary"];
  EXPECT_EQ(summary["bad_checksum"].get<int>(), 0);
  EXPECT_EQ(summary["resyncs"].get<int>(), 0);
  EXPECT_EQ(summary["bytes_skipped"].get<int>(), 0);
  EXPECT_EQ(summary["frames"].get<std::size_t>(), mtdata2 + edges + other);
  EXPECT_EQ(mtdata2, samples);
  EXPECT_EQ(other, 0u);
  // Every closure closes once and opens once; the platform starts resting on magnet 0, so
  // the first closure's close edge is the switch's initial level.
  EXPECT_EQ(closed, closures);
  EXPECT_NEAR(static_cast<double>(edges), 2.0 * static_cast<double>(closures), 1.0);
  // 300 s at 150 °/s with 4 magnets: 500 closures (+ the one at rest).
  EXPECT_NEAR(static_cast<double>(closures), 501.0, 3.0);
}

}  // namespace
}  // namespace rimu::test
