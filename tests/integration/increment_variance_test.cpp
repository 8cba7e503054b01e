// The published increment variances (`dth_var`, `dv_var`) against what the increments
// really erred by, through the real binaries: rimu-sim (--truth) → rimud --replay in each
// mode → rimuctl eval --json's `variance` blocks: per axis the mean published variance over
// the outputs over the mean squared error of their increments against the truth.
//
// A run is one sensor: its turn-on biases are one draw, which a spread (the prior of the
// axial accelerometer and of pass-through outputs) cannot be checked against. So the
// simulated sensor's turn-on biases are set to ±1σ of rimud's prior (0.1 °/s, 2 mg, the
// defaults); rimud knows the site (latitude: the Earth's axial rate is kept, not absorbed).
// Fixed seeds. docs/consumers.md "Variances" lists the ratios and what is not modelled.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

const std::string sim_examples = std::string(RIMU_SOURCE_DIR) + "/config/examples/";

/// rimu-sim with the sensor at ±1σ of rimud's default prior, seed 1 unless given (the triad of
/// before issue 19: its non-orthogonality, case misalignment, asymmetry, g-sensitivity and
/// warm-up off).
void simulate_sensor(const TempDir& d, const std::string& name, const std::vector<std::string>& extra,
                     const std::string& seed = "1") {
  std::vector<std::string> args = {"--seed", seed, "--set", "sensor.gyro.turn_on_bias_dps=[0.1,-0.1,0.1]",
                                   "--set", "sensor.acc.turn_on_bias_mg=[2,-2,2]",
                                   "--out", d.file(name + ".bin"), "--truth", d.file(name + ".truth")};
  for (const char* key : {"gyro.non_orthogonality_mrad", "gyro.case_misalignment_mrad", "gyro.scale_asymmetry_ppm",
                          "gyro.g_sensitivity_dps_per_g", "gyro.warmup_bias_dps", "acc.non_orthogonality_mrad",
                          "acc.case_misalignment_mrad", "acc.scale_asymmetry_ppm", "acc.warmup_bias_mg"}) {
    args.insert(args.end(), {"--set", std::string("sensor.") + key + "=0"});
  }
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult sim = run_process(bin("rimu-sim"), args);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
}

/// rimud --replay in `mode`, then rimuctl eval --json (with `eval_extra`).
/// `site_extra`: further `site` members, e.g. R"(,"lever_arm_mm":{"x":4})".
nlohmann::json replay_and_eval(const TempDir& d, const std::string& name, const std::string& mode,
                               const std::vector<std::string>& eval_extra, const std::string& site_extra = "") {
  const std::string tag = name + "." + mode + (site_extra.empty() ? "" : ".site");
  const std::string cfg = d.file(tag + ".json");
  std::ofstream(cfg) << R"({"rm":{"mode":")" << mode << R"("},"site":{"latitude_deg":50.45)" << site_extra << "}}";
  const std::string out = d.file(tag + ".jsonl");
  const ProcessResult r = run_process(bin("rimud"), {"--config", cfg, "--replay", d.file(name + ".bin"), "--jsonl", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> args = {"eval", "--jsonl", out, "--truth", d.file(name + ".truth"), "--json"};
  args.insert(args.end(), eval_extra.begin(), eval_extra.end());
  const ProcessResult ev = run_process(bin("rimuctl"), args);
  EXPECT_EQ(ev.exit_code, 0) << ev.err;
  return nlohmann::json::parse(ev.out);
}

/// Both ratios of the block, per axis, within [0.8, 1.25] (where `axes` says so).
void expect_consistent(const nlohmann::json& block, const std::string& what, const std::string& dth_axes = "xyz",
                       const std::string& dv_axes = "xyz") {
  ASSERT_TRUE(block.is_object()) << what << ": no variance block";
  EXPECT_GT(block["outputs"].get<int>(), 50) << what;
  const std::string names = "xyz";
  for (int k = 0; k < 3; ++k) {
    if (dth_axes.find(names[k]) != std::string::npos) {
      const double r = block["dth_ratio"][k].get<double>();
      EXPECT_TRUE(r >= 0.8 && r <= 1.25) << what << " dth " << names[k] << ": " << r;
    }
    if (dv_axes.find(names[k]) != std::string::npos) {
      const double r = block["dv_ratio"][k].get<double>();
      EXPECT_TRUE(r >= 0.8 && r <= 1.25) << what << " dv " << names[k] << ": " << r;
    }
  }
}

TEST(IncrementVariances, StandingVehicleEveryModeEveryAxis) {
  TempDir d;
  simulate_sensor(d, "standing", {});  // the paper's vertical case: 30 s locked, then 150 °/s
  for (const std::string mode : {"increment", "paper", "continuous"}) {
    const nlohmann::json j = replay_and_eval(d, "standing", mode, {});
    expect_consistent(j["variance"], "standing " + mode);
    // rm:false (the locked start): the uncompensated increment, its bias the prior. In
    // continuous mode the few samples between the platform starting and the turn being
    // detected carry its rate below the detection threshold (docs/consumers.md): not z.
    expect_consistent(j["variance_passthrough"], "standing " + mode + " rm:false", mode == "continuous" ? "xy" : "xyz");
  }
}

TEST(IncrementVariances, MovingVehicleEveryMode) {
  // A car in town (sim-drive.json: tilt, magnet errors, 0.1 % axial scale error, ripple,
  // vibration, the accelerometers 4 mm off the axis); the window is the drive, from the
  // vehicle's first motion. `paper` holds one sample over its interval and `continuous`
  // extrapolates the phase: what the body's motion changes within the interval is their
  // measured method term (ModeErrorEstimate), without which their ratios were 0.002–0.5.
  // Two drives (seeds 1, 2), their ratios averaged: one 300 s drive's ratio of 500 outputs
  // whose errors share the bias drift scatters by ~0.1 (seed 1's increment dth z: 0.77,
  // seeds 2 and 3: 1.09, 1.01), which the [0.8, 1.25] band cannot hold.
  // The drives end at 486 s instead of sim-drive.json's 520 s: the window is 300 s from the
  // first motion at 182 s, to 482 s, and the simulation and rimud are causal, so every output
  // in it is the same (the variance blocks and the in-plane error measured identical, bit for
  // bit, in every mode and for both seeds); what came after the window was simulated,
  // replayed and read for nothing.
  TempDir d;
  for (const char* seed : {"1", "2"})
    simulate_sensor(d, std::string("drive") + seed,
                    {"--config", sim_examples + "sim-drive.json", "--set", "duration_s=486"}, seed);
  const auto pooled = [&](const std::string& mode, const std::string& site_extra) {
    nlohmann::json p;
    for (const char* seed : {"1", "2"}) {
      const nlohmann::json j = replay_and_eval(d, std::string("drive") + seed, mode, {"--after-motion", "0"}, site_extra);
      if (p.is_null()) {
        p = j;
        continue;
      }
      for (const char* block : {"variance"})
        for (const char* key : {"dth_ratio", "dv_ratio"})
          for (int k = 0; k < 3; ++k)
            p[block][key][k] = 0.5 * (p[block][key][k].get<double>() + j[block][key][k].get<double>());
      p["acc_inplane_mg"] = 0.5 * (p["acc_inplane_mg"].get<double>() + j["acc_inplane_mg"].get<double>());
    }
    return p;
  };
  for (const std::string mode : {"paper", "continuous"}) expect_consistent(pooled(mode, "")["variance"], "drive " + mode);
  // `increment` with the lever arm known (site.lever_arm_mm): every axis. Unknown, the
  // turns' centripetal 2·Ω·ψ̇·r stays in the in-plane accelerometers, which the variance
  // does not hold (docs/consumers.md): their ratio is checked to 0.6 only. (With point
  // samples the known lever arm made the in-plane acceleration error smaller, seed 1: 0.025
  // → 0.016 mg; with interval means it does not, 0.014 → 0.026 mg: docs/method-implementation.md
  // "Not done / limits".)
  const std::string lever = R"(,"lever_arm_mm":{"x":4})";
  const nlohmann::json known = pooled("increment", lever);
  expect_consistent(known["variance"], "drive increment, lever arm known");
  const nlohmann::json unknown = pooled("increment", "");
  expect_consistent(unknown["variance"], "drive increment", "xyz", "z");
  for (int k = 0; k < 2; ++k) {
    const double r = unknown["variance"]["dv_ratio"][k].get<double>();
    EXPECT_TRUE(r >= 0.6 && r <= 1.25) << "drive dv " << k << ": " << r;
  }
}

}  // namespace
}  // namespace rimu::test
