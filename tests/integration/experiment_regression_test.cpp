// A fixed-seed regression test pinning the experiment's table (issue 3): the paper's three
// cases at 100 Hz, seed 1, through the real binaries: rimu-sim → rimud --replay →
// rimuctl eval. The figures are deterministic for a seed; the tolerances allow for
// floating-point differences between builds (sanitizers, optimisation), and catch a real
// regression of the algorithm (the X/Y errors are ~1.3× the white-noise floor; a broken
// phase, bias or axial calibration moves them by whole multiples).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/integration/run_process.hpp"

namespace rimu::test {
namespace {

const std::string examples = std::string(RIMU_SOURCE_DIR) + "/config/examples/";

struct Pinned {
  const char* sim;   // config/examples/sim-*.json
  const char* mode;  // rm.mode
  double eps[3];     // ε(300 s) [deg]
  double acc_mg[2];  // in-plane mean acceleration error [mg]
  double z_drift = NAN;  // eval's axial drift since the axial scale's revolution window [deg]
};

nlohmann::json run_case(const TempDir& d, const Pinned& p) {
  const std::string stream = d.file(std::string(p.sim) + ".bin");
  const std::string truth = d.file(std::string(p.sim) + ".truth.jsonl");
  std::vector<std::string> sim_args = {"--config", examples + "sim-" + p.sim + ".json", "--set",
                                       "duration_s=360", "--seed", "1", "--out", stream, "--truth", truth};
  if (std::string(p.sim) == "static") sim_args.insert(sim_args.end(), {"--set", "platform.locked_s=1000"});
  const ProcessResult sim = run_process(bin("rimu-sim"), sim_args);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  const std::string cfg = d.file(std::string("rm-") + p.sim + "-" + p.mode + ".json");
  {
    // The horizontal case's axis points south (vehicle roll 90°, yaw 0): its azimuth lets
    // the axial calibration keep the Earth's axial rate, as scripts/experiments.py does.
    const bool horizontal = std::string(p.sim) == "horizontal";
    std::ofstream f(cfg);
    f << R"({"site":{"latitude_deg":50.45)" << (horizontal ? R"(,"axis_azimuth_deg":180)" : "")
      << R"(},"rm":{"mode":")" << p.mode << R"("}})";
  }
  const std::string out = d.file(std::string(p.sim) + "." + p.mode + ".jsonl");
  const ProcessResult rep = run_process(bin("rimud"), {"--config", cfg, "--replay", stream, "--jsonl", out});
  EXPECT_EQ(rep.exit_code, 0) << rep.err;
  const ProcessResult ev =
      run_process(bin("rimuctl"), {"eval", "--jsonl", out, "--truth", truth, "--from", "52", "--json"});
  EXPECT_EQ(ev.exit_code, 0) << ev.err;
  return nlohmann::json::parse(ev.out);
}

// Seed 1's figures of scripts/experiments.py, one test a case (ctest runs them side by side).
const Pinned table2_cases[] = {
    {"static", "increment", {16.4977, -53.6698, 6.0010}, {2.8799, 1.9621}},
    // Axial calibration: bias over the whole locked time, scale over 8 revolutions
    // (31.5–50.8 s, the first closure in the spin-up ramp: its centre found in angle);
    // seed 1 is a drift draw: −3.02° drift since the scale window, +0.62° white noise in
    // it (docs/results.md, per-seed table). With time-midpoint centres it was −2.89°.
    // Since the moving-vehicle core: the body frame is the platform frame (the static run's
    // x acceleration moved by g·τ, the 0.25° tilt), the bias and coupling learned from the
    // lock and standing revolutions (X/Y), and the axial bias refreshed while standing (Z:
    // −2.49° → −0.45°; the drift since the scale window is unchanged). The detector then no
    // longer took the axial calibration's arrival for a turn (a false vehicle_moving at
    // 51 s): the standstill updates start 5 s earlier, Z −0.45° → −0.53° (a drift draw).
    {"vertical", "increment", {0.1125, 0.0087, -0.5341}, {0.0081, -0.0300}, -3.023},
    {"vertical", "paper", {0.9647, 1.5995, 54.9676}, {0.0307, -0.0283}},
    {"horizontal", "increment", {0.1125, 0.0086, -0.5364}, {0.0099, -0.0349}, -3.023},
    {"horizontal", "paper", {0.9647, 1.5995, 54.9659}, {0.1564, -0.1758}},
};

class Table2FiguresSeed1 : public testing::TestWithParam<Pinned> {};

TEST_P(Table2FiguresSeed1, AsPinned) {
  const Pinned& p = GetParam();
  TempDir d;
  const nlohmann::json j = run_case(d, p);
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const double got = j["axes"][axes[k]]["eps_deg"].get<double>();
    EXPECT_NEAR(got, p.eps[k], std::max(0.02, 0.03 * std::abs(p.eps[k]))) << "eps " << axes[k];
  }
  for (int k = 0; k < 2; ++k) {
    const double got = j["axes"][axes[k]]["acc_err_mg"].get<double>();
    EXPECT_NEAR(got, p.acc_mg[k], std::max(0.02, 0.05 * std::abs(p.acc_mg[k]))) << "acc " << axes[k];
  }
  if (!std::isnan(p.z_drift)) {
    // rimuctl eval reads the scale window from the `axial_calibrated` event.
    EXPECT_NEAR(j["axes"]["z"]["eps_drift_deg"].get<double>(), p.z_drift, 0.02);
  }
  // The yardstick's own floor: MTi-1 gyro noise over 300 s.
  EXPECT_NEAR(j["floor"]["eps_deg"].get<double>(), 0.1212, 0.0005);
}

INSTANTIATE_TEST_SUITE_P(ExperimentRegression, Table2FiguresSeed1, testing::ValuesIn(table2_cases),
                         [](const testing::TestParamInfo<Pinned>& i) {
                           return std::string(i.param.sim) + "_" + i.param.mode;
                         });

}  // namespace
}  // namespace rimu::test
