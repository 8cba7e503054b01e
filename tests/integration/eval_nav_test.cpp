// rimuctl eval --nav (the navigation yardstick) on a short rimu-sim drive through the real
// rimud --replay: the JSON's rows and fields, the truth's own increments scoring ≈ 0 (the
// yardstick's check of frames, signs and gravity), the white-noise floor and rimu's outputs
// above it, the human table, and the errors for unusable inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_process.hpp"
#include "tests/support/shared_files.hpp"

namespace rimu::test {
namespace {

/// The drive and its replay, made once per build (shared_files) and read by each test's process.
class EvalNav : public ::testing::Test {
 protected:
  // 20 s locked, 2 s spin-up, 20 s standing, then 125 s of the `drive` profile at 100 Hz:
  // one window of 120 s from the first moving sample.
  static std::vector<std::string> sim_args() {
    return {"--config", std::string(RIMU_SOURCE_DIR) + "/config/examples/sim-drive.json", "--set", "duration_s=167",
            "--set", "platform.locked_s=20", "--set", "vehicle.standstill_s=20", "--seed", "2"};
  }
  static constexpr const char* rimud_json = R"({"rm":{"mode":"continuous"},"site":{"latitude_deg":50.45}})";

  static std::string make_run(const std::filesystem::path& d) {
    const std::string stream = (d / "drive.bin").string();
    std::vector<std::string> args = sim_args();
    args.insert(args.end(), {"--out", stream, "--truth", (d / "drive.truth.jsonl").string()});
    const ProcessResult sim = run_process(bin("rimu-sim"), args);
    if (sim.exit_code != 0) return "rimu-sim: " + sim.err;
    const std::string cfg = (d / "rimud.json").string();
    std::ofstream(cfg) << rimud_json;
    const ProcessResult rep =
        run_process(bin("rimud"), {"--config", cfg, "--replay", stream, "--jsonl", (d / "drive.continuous.jsonl").string()});
    return rep.exit_code == 0 ? "" : "rimud --replay: " + rep.err;
  }

  static void SetUpTestSuite() {
    dir_ = new TempDir();
    std::vector<std::string> key = sim_args();
    key.push_back(rimud_json);
    const SharedFiles run = shared_files("eval-nav", key, make_run);
    ASSERT_TRUE(run.error.empty()) << run.error;
    truth_ = (run.dir / "drive.truth.jsonl").string();
    run_ = (run.dir / "drive.continuous.jsonl").string();
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;  ///< this test's own files
  static std::string truth_, run_;
};
TempDir* EvalNav::dir_ = nullptr;
std::string EvalNav::truth_, EvalNav::run_;

TEST_F(EvalNav, JsonRowsTruthNearZeroRunAboveIt) {
  const ProcessResult ev =
      run_process(bin("rimuctl"), {"eval", "--nav", "--truth", truth_, "--jsonl", run_, "--window", "30", "--json"});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  const nlohmann::json j = nlohmann::json::parse(ev.out);
  EXPECT_EQ(j["run_mode"], "continuous");
  EXPECT_EQ(j["horizons_s"], nlohmann::json::array({60.0, 120.0}));
  ASSERT_GE(j["window_starts"].size(), 1u);
  EXPECT_GE(j["window_starts"][0].get<double>(), j["vehicle_first_moving"].get<double>());
  for (const char* row : {"run", "truth", "truth_run_intervals", "floor"}) {
    for (const char* h : {"60", "120"}) {
      const nlohmann::json& r = j["rows"][row][h];
      ASSERT_GE(r["windows"].get<int>(), 1) << row << " " << h;
      for (const char* q : {"pos_h_m", "vel_h_m_s", "heading_deg"})
        for (const char* s : {"mean", "rms", "max"}) ASSERT_TRUE(std::isfinite(r[q][s].get<double>())) << row << h << q;
    }
  }
  // The truth's exact increments: millimetres (measured < 0.5 mm after 60 s, 3 mm after 120 s).
  const nlohmann::json& t60 = j["rows"]["truth"]["60"];
  EXPECT_LT(t60["pos_h_m"]["max"].get<double>(), 0.05);
  EXPECT_LT(t60["vel_h_m_s"]["max"].get<double>(), 0.005);
  EXPECT_LT(t60["heading_deg"]["max"].get<double>(), 1e-4);
  EXPECT_LT(j["rows"]["truth"]["120"]["pos_h_m"]["max"].get<double>(), 0.2);
  // The floor (3 draws pooled) and the run are far above the truth; the run is finite.
  EXPECT_EQ(j["rows"]["floor"]["60"]["windows"].get<int>(), 3 * j["rows"]["run"]["60"]["windows"].get<int>());
  for (const char* h : {"60", "120"}) {
    const double truth_pos = j["rows"]["truth"][h]["pos_h_m"]["rms"].get<double>();
    EXPECT_GT(j["rows"]["floor"][h]["pos_h_m"]["rms"].get<double>(), 100.0 * truth_pos) << h;
    EXPECT_GT(j["rows"]["run"][h]["pos_h_m"]["rms"].get<double>(), 100.0 * truth_pos) << h;
    EXPECT_GT(j["run_over_floor"][h]["pos_h"].get<double>(), 0.0) << h;
  }
}

TEST_F(EvalNav, HumanTable) {
  const ProcessResult ev = run_process(bin("rimuctl"), {"eval", "--nav", "--truth", truth_, "--jsonl", run_});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  for (const char* s : {"after 60 s", "after 120 s", "run (continuous)", "truth increments", "white-noise floor (3 draws)"})
    EXPECT_NE(ev.out.find(s), std::string::npos) << s << "\n" << ev.out;
}

TEST_F(EvalNav, TheAxialInstabilityFloorIsAboveTheWhiteNoise) {
  // rimu-sim's truth states the gyros' Gauss–Markov bias ("nb"): the row with the one on the
  // platform axis (vertical here: it turns the heading) added to the floor's white noise.
  const ProcessResult ev =
      run_process(bin("rimuctl"), {"eval", "--nav", "--truth", truth_, "--jsonl", run_, "--window", "30", "--json"});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  const nlohmann::json j = nlohmann::json::parse(ev.out);
  const nlohmann::json& fa = j["rows"]["floor_axial"]["120"];
  const nlohmann::json& fl = j["rows"]["floor"]["120"];
  ASSERT_EQ(fa["windows"], fl["windows"]);
  // Measured: heading 0.36° against 0.12° RMS after 120 s; the same white noise otherwise.
  EXPECT_GT(fa["heading_deg"]["rms"].get<double>(), 2.0 * fl["heading_deg"]["rms"].get<double>());
  EXPECT_GT(j["run_over_floor_axial"]["120"]["heading"].get<double>(), 0.0);
  EXPECT_LT(j["run_over_floor_axial"]["120"]["heading"].get<double>(), j["run_over_floor"]["120"]["heading"].get<double>());
}

TEST_F(EvalNav, AidedOutages) {
  // 20 s of aided driving, then outages every 30 s: two fit 60 s before the data ends, none 120 s.
  const ProcessResult ev = run_process(bin("rimuctl"), {"eval", "--nav", "--aided", "--aided-for", "20", "--truth",
                                                        truth_, "--jsonl", run_, "--window", "30", "--json"});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  const nlohmann::json j = nlohmann::json::parse(ev.out);
  const double first = j["vehicle_first_moving"].get<double>();
  EXPECT_DOUBLE_EQ(j["aided"]["filter_start"].get<double>(), first);
  EXPECT_EQ(j["aided"]["gnss_period_s"], 1.0);
  ASSERT_EQ(j["window_starts"].size(), 2u);
  EXPECT_NEAR(j["window_starts"][0].get<double>(), first + 20.0, 0.011);
  for (const char* row : {"run", "truth", "truth_run_intervals", "floor", "floor_axial"}) {
    EXPECT_GE(j["rows"][row]["60"]["windows"].get<int>(), 2) << row;
    EXPECT_EQ(j["rows"][row]["120"]["windows"].get<int>(), 0) << row;
  }
  // The truth's exact increments through the filter: what it could not tell from its noise
  // model after only 20 s of aiding, metres (measured 8.6 m); the floor and the run above it.
  const double truth60 = j["rows"]["truth"]["60"]["pos_h_m"]["rms"].get<double>();
  EXPECT_LT(truth60, 20.0);
  EXPECT_GT(j["rows"]["floor"]["60"]["pos_h_m"]["rms"].get<double>(), truth60);
  EXPECT_GT(j["rows"]["run"]["60"]["pos_h_m"]["rms"].get<double>(), truth60);
  // The human table names the filter.
  const ProcessResult table = run_process(bin("rimuctl"), {"eval", "--nav", "--aided", "--aided-for", "20", "--truth",
                                                           truth_, "--jsonl", run_});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("GNSS/INS filter"), std::string::npos) << table.out;
  // Too long an aided stretch for the data: says so.
  const ProcessResult too_long = run_process(bin("rimuctl"), {"eval", "--nav", "--aided", "--aided-for", "200",
                                                              "--truth", truth_, "--jsonl", run_});
  EXPECT_EQ(too_long.exit_code, 1);
  EXPECT_NE(too_long.err.find("aided"), std::string::npos) << too_long.err;
  // --aided needs --nav, --aided-for needs --aided.
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--aided", "--truth", truth_, "--jsonl", run_}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--nav", "--aided-for", "20", "--truth", truth_, "--jsonl", run_})
                .exit_code,
            64);
}

TEST_F(EvalNav, UnusableInputsSayWhy) {
  // --nav needs --truth; --window needs --nav.
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--nav", "--jsonl", run_}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--truth", truth_, "--jsonl", run_, "--window", "30"}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--nav", "--truth", truth_, "--jsonl", run_, "--window", "0.5"}).exit_code,
            64);
  // A truth without the navigation state (an older rimu-sim's).
  const std::string old = dir_->file("old.truth.jsonl");
  std::ofstream(old) << R"({"type":"sample","t":1,"f":[0,0,9.8],"w":[0,0,0]})" "\n"
                     << R"({"type":"sample","t":2,"f":[0,0,9.8],"w":[0,0,0]})" "\n";
  const ProcessResult r = run_process(bin("rimuctl"), {"eval", "--nav", "--truth", old, "--jsonl", run_});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("\"pos\""), std::string::npos) << r.err;
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--nav", "--truth", dir_->file("none"), "--jsonl", run_}).exit_code, 66);
}

}  // namespace
}  // namespace rimu::test
