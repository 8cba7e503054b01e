// A fixed-seed regression test pinning the experiment's table (issue 3): the paper's three
// cases at 100 Hz, seed 1, through the real binaries: rimu-sim → rimud --replay →
// rimuctl eval. The figures are deterministic for a seed; the tolerances allow for
// floating-point differences between builds (sanitizers, optimisation), and catch a real
// regression of the algorithm (the X/Y errors are ~1.3× the white-noise floor; a broken
// phase, bias or axial calibration moves them by whole multiples).
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/run_process.hpp"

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
    // Since issue 19 the samples are interval means (the simulator's internal integration at
    // 1000 Hz draws other noise: every figure is a new draw; seed 1's axial drift since the
    // scale window is now +1.04°, it was a −3.02° drift draw), gravity is normal gravity at
    // the latitude, and the axial accelerometer is estimated at standstills. Before: static
    // ε 16.50 −53.67 6.00, vertical increment 0.1125 0.0087 −0.5341 (acc 0.0081 −0.0300),
    // vertical paper 0.96 1.60 54.97, horizontal increment 0.1125 0.0086 −0.5364.
    {"static", "increment", {16.5683, -52.7592, 6.7032}, {2.8524, 2.0007}},
    // Session 11: the axial bias followed by a Kalman filter over its Gauss–Markov model at
    // the standstill (AxialZupt): Z 0.3519 → 0.0170° (vertical), 0.3495 → 0.0147° (horizontal).
    // Between session 11 and session 16 Z moved 0.0170 → 0.0359° (vertical) and 0.0147 →
    // 0.0337° (horizontal), inside the 0.02° tolerance, with the axial bias's standstill
    // refresh of sessions 12–15 (the revolution check, the tracked azimuth); pinned anew.
    {"vertical", "increment", {-0.1453, 0.0461, 0.0359}, {-0.0101, -0.0258}, 1.036},
    {"vertical", "paper", {-0.4493, 1.6443, 55.6760}, {-0.0285, 0.0632}},
    // Session 16: the in-plane gyros' g-sensitivity estimated at the standstill
    // (GyroGSensitivity). This sensor has none, so the estimate is the standing window's own
    // noise, shrunk by the prior: ε X/Y −0.1453 0.0460 (the vertical case's noise draw) →
    // −0.0285 −0.0755, ~1× the floor beyond the realised noise where it was 0.
    // Session 18: the in-plane accelerometers' common scale estimated at the standstill
    // (InPlaneScale) makes the standing |f_xy| what |f| = γ says: acc y −0.0307 → +0.0043 mg.
    // This sensor's scale errors are 0; the −23 ppm taken is mostly the lever arm's
    // centripetal force, which the rate's 2 % ripple at one cycle per turn leaves partly
    // unmodulated (a constant 0.056 mg in the body frame; without the lever arm: +5 ppm, the
    // 60 s window's noise).
    {"horizontal", "increment", {-0.0285, -0.0755, 0.0337}, {-0.0171, 0.0043}, 1.036},
    {"horizontal", "paper", {-0.4493, 1.6443, 55.6742}, {0.0844, -0.1104}},
};

class Table2FiguresSeed1 : public testing::TestWithParam<Pinned> {};

TEST_P(Table2FiguresSeed1, AsPinned) {
  const Pinned& p = GetParam();
  TempDir d;
  const nlohmann::json j = run_case(d, p);
  const char* axes[3] = {"x", "y", "z"};
  std::printf("[ measure  ] %s %s: eps %.4f %.4f %.4f deg, acc %.4f %.4f mg, z drift %.3f deg\n", p.sim, p.mode,
              j["axes"]["x"]["eps_deg"].get<double>(), j["axes"]["y"]["eps_deg"].get<double>(),
              j["axes"]["z"]["eps_deg"].get<double>(), j["axes"]["x"]["acc_err_mg"].get<double>(),
              j["axes"]["y"]["acc_err_mg"].get<double>(), j["axes"]["z"].value("eps_drift_deg", NAN));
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
