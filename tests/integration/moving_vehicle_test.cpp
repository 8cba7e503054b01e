// The moving vehicle through the real binaries: rimu-sim (drive profiles) → rimud
// --replay (--state) → rimuctl eval / calibration. Fixed seeds; what is compared is the
// algorithm's own effect (the same noise draws run with and without an estimate).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

const std::string examples = std::string(RIMU_SOURCE_DIR) + "/config/examples/";

/// A short drive: 30 s locked, 2 s spin-up, `standstill` s standing, then `driving` s (≥ 130 s
/// of the route).
std::string simulate(const TempDir& d, const std::string& name, const std::string& profile,
                     const std::string& mounting, double standstill, int seed = 3,
                     const std::vector<std::string>& extra = {}, double driving = 140.0) {
  const std::string stream = d.file(name + ".bin");
  std::vector<std::string> args = {"--config", examples + "sim-drive.json", "--set", "vehicle.profile=" + profile, "--set",
                                   "vehicle.mounting=" + mounting, "--set", "vehicle.standstill_s=" + std::to_string(standstill),
                                   "--set", "duration_s=" + std::to_string(32.0 + standstill + driving), "--seed",
                                   std::to_string(seed), "--out", stream, "--truth", d.file(name + ".truth")};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult sim = run_process(bin("rimu-sim"), args);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  return stream;
}

std::vector<nlohmann::json> replay_run(const TempDir& d, const std::string& name, const std::string& rm_json,
                                   const std::vector<std::string>& extra = {}) {
  const std::string cfg = d.file(name + ".rimud.json");
  std::ofstream(cfg) << rm_json;
  std::vector<std::string> args = {"--config", cfg, "--replay", d.file(name + ".bin"), "--jsonl", d.file(name + ".jsonl")};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = run_process(bin("rimud"), args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> lines;
  std::ifstream in(d.file(name + ".jsonl"));
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  return lines;
}

/// X/Y ε beyond the realised noise (rms of the axes, deg), in-plane acc error (mg), |ε_Z| (deg)
/// over the 120 s from 10 s after the vehicle first moves.
struct Score {
  double xy = 0, acc = 0, z = 0;
};
Score evaluate(const TempDir& d, const std::string& run, const std::string& truth, double standstill) {
  const ProcessResult ev =
      run_process(bin("rimuctl"), {"eval", "--jsonl", d.file(run + ".jsonl"), "--truth", d.file(truth + ".truth"),
                                   "--from", std::to_string(32.0 + standstill + 10.0), "--at", "120", "--json"});
  EXPECT_EQ(ev.exit_code, 0) << ev.err;
  const nlohmann::json j = nlohmann::json::parse(ev.out);
  const double x = j["axes"]["x"]["eps_excess_deg"], y = j["axes"]["y"]["eps_excess_deg"];
  return {std::hypot(x, y) / std::sqrt(2.0), j["acc_inplane_mg"].get<double>(),
          std::abs(j["axes"]["z"]["eps_deg"].get<double>())};
}

/// The run's last `status` message (empty when there is none).
nlohmann::json last_status(const std::vector<nlohmann::json>& lines) {
  nlohmann::json last;
  for (const auto& j : lines)
    if (j.value("type", "") == "status") last = j;
  return last;
}

/// A state directory for `rimud --state` inside the test's folder.
std::filesystem::path state_dir(const TempDir& d) {
  const std::filesystem::path state = d.path() / "state";
  std::filesystem::create_directory(state);
  return state;
}

bool has_event(const std::vector<nlohmann::json>& lines, const std::string& name) {
  for (const auto& j : lines)
    if (j.value("type", "") == "event" && j.value("event", "") == name) return true;
  return false;
}

TEST(MovingVehicle, DetectorStatusAndQuality) {
  TempDir d;
  simulate(d, "drive", "drive", "vertical", 40.0);
  const auto lines = replay_run(d, "drive", "{}");
  EXPECT_TRUE(has_event(lines, "vehicle_standing"));
  EXPECT_TRUE(has_event(lines, "vehicle_moving"));
  EXPECT_TRUE(has_event(lines, "coupling_learned"));
  bool standing = false, moving = false, quality = false;
  for (const auto& j : lines) {
    if (j.value("type", "") != "status") continue;
    standing |= j.value("vehicle", "") == "standing";
    moving |= j.value("vehicle", "") == "moving";
    quality |= j.contains("rm_quality");
    if (j.value("rm_quality", "") == "degraded") {
      EXPECT_TRUE(j.contains("rm_quality_reason")) << j.dump();
    }
  }
  EXPECT_TRUE(standing && moving && quality);
  // Rough roads: rm_quality says degraded (strong motion) while they last.
  simulate(d, "rough", "rough", "vertical", 40.0);
  bool strong = false;
  for (const auto& j : replay_run(d, "rough", "{}"))
    strong |= j.value("event", "") == "rm_degraded" && j.value("reason", "") == "strong_motion";
  EXPECT_TRUE(strong);
}

// A lateral axis standing, a sensor whose in-plane g-sensitivity the rotation leaves (s 0.0025,
// a −0.002 °/s/g: 11.5 °/h of level gyro bias), low noise so that 150 s tell it to 0.0002: the
// daemon estimates it, removes it from the outputs, saves it, and the next start applies it
// from its first output.
TEST(MovingVehicle, TheGyrosGSensitivityIsEstimatedOnAHorizontalAxisAndKept) {
  TempDir d;
  const std::filesystem::path state = state_dir(d);
  const std::vector<std::string> sensor = {"--set", "sensor.gyro.g_sensitivity_dps_per_g=[0.003,0.002,0,-0.002,0.002,0,0,0,0]",
                                           "--set", "sensor.gyro.noise_density_dps_rthz=0.002"};
  simulate(d, "gs", "none", "lateral", 150.0, 3, sensor);
  const std::string site = R"("site":{"latitude_deg":50.45,"axis_azimuth_deg":0},"sensor":{"gyro":{"noise_density_dps_rthz":0.002}})";
  const auto lines = replay_run(d, "gs", "{" + site + "}", {"--state", state.string()});
  EXPECT_TRUE(has_event(lines, "g_sensitivity_estimated"));
  nlohmann::json last = last_status(lines);
  ASSERT_TRUE(last.contains("installation"));
  const nlohmann::json& inst = last["installation"];
  EXPECT_EQ(inst.value("g_sensitivity", ""), "estimated") << inst.dump();
  ASSERT_TRUE(inst.contains("g_sensitivity_dps_per_g")) << inst.dump();
  EXPECT_NEAR(inst["g_sensitivity_dps_per_g"][0].get<double>(), 0.0025, 0.0004) << inst.dump();
  EXPECT_NEAR(inst["g_sensitivity_dps_per_g"][1].get<double>(), -0.0020, 0.0004) << inst.dump();
  const Score with = evaluate(d, "gs", "gs", 150.0);
  // The same stream without the estimate: the error stays in the in-plane outputs.
  std::filesystem::copy_file(d.file("gs.bin"), d.file("gs-off.bin"));
  replay_run(d, "gs-off", "{" + site + R"(,"rm":{"g_sensitivity":false}})", {});
  const Score without = evaluate(d, "gs-off", "gs", 150.0);
  EXPECT_GT(without.xy, 5.0 * with.xy) << "with " << with.xy << "°, without " << without.xy << "°";
  // Saved, shown, and applied by the next start (another noise draw of the same sensor).
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(state / "calibration.json"));
  ASSERT_TRUE(saved.contains("gyro_g_sensitivity_s")) << saved.dump();
  EXPECT_GT(saved["gyro_g_sensitivity_s"][0].get<double>(), 100.0);
  EXPECT_GT(saved["gyro_g_sensitivity_s"][1].get<double>(), 100.0);
  const ProcessResult show = run_process(bin("rimuctl"), {"calibration", "show", "--state", state.string()});
  EXPECT_NE(show.out.find("g-sens"), std::string::npos) << show.out;
  simulate(d, "gs2", "none", "lateral", 150.0, 4, sensor);
  const auto next = replay_run(d, "gs2", "{" + site + "}", {"--state", state.string()});
  EXPECT_TRUE(has_event(next, "calibration_loaded"));
  EXPECT_FALSE(has_event(next, "g_sensitivity_estimated")) << "it was already";
  bool first_rotating_estimated = false, seen_rotating = false;
  for (const auto& j : next) {
    if (j.value("type", "") != "status" || j.value("state", "") != "rotating" || seen_rotating) continue;
    seen_rotating = true;
    first_rotating_estimated = j["installation"].value("g_sensitivity", "") == "estimated";
  }
  EXPECT_TRUE(first_rotating_estimated);
}

// A lateral axis standing, in-plane accelerometers whose scale errors are 700 and 500 ppm: the
// rotation leaves their mean, 600 ppm, along gravity (0.6 mg). The daemon estimates it against
// normal gravity, removes it, saves it, and `rimuctl calibration show` tells it.
TEST(MovingVehicle, TheInPlaneScaleIsEstimatedOnAHorizontalAxisAndKept) {
  TempDir d;
  const std::filesystem::path state = state_dir(d);
  simulate(d, "ips", "none", "lateral", 150.0, 3, {"--set", "sensor.acc.scale_error_ppm=[700,500,0]"}, 130.0);
  const std::string site = R"("site":{"latitude_deg":50.45,"axis_azimuth_deg":0})";
  const auto lines = replay_run(d, "ips", "{" + site + "}", {"--state", state.string()});
  EXPECT_TRUE(has_event(lines, "in_plane_scale_estimated"));
  nlohmann::json last = last_status(lines);
  ASSERT_TRUE(last.contains("installation"));
  EXPECT_EQ(last["installation"].value("in_plane_scale", ""), "estimated") << last["installation"].dump();
  ASSERT_TRUE(last["bias"].contains("in_plane_scale")) << last["bias"].dump();
  EXPECT_NEAR(last["bias"]["in_plane_scale"].get<double>(), 600e-6, 60e-6);
  const Score with = evaluate(d, "ips", "ips", 150.0);
  std::filesystem::copy_file(d.file("ips.bin"), d.file("ips-off.bin"));
  replay_run(d, "ips-off", "{" + site + R"(,"rm":{"in_plane_scale":false}})", {});
  const Score without = evaluate(d, "ips-off", "ips", 150.0);
  EXPECT_GT(without.acc, 0.35) << "mg (the rms of the two axes): 600 ppm of gravity, 0.6 mg, stays along it";
  EXPECT_LT(with.acc, 0.05) << "mg (without: " << without.acc << ")";
  std::printf("[ measure  ] in-plane acc error %.3f mg with the estimate, %.3f mg without\n", with.acc, without.acc);
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(state / "calibration.json"));
  EXPECT_GT(saved.value("in_plane_scale_s", 0.0), 50.0) << saved.dump();
  EXPECT_NEAR(saved.value("in_plane_scale", 0.0), 600e-6, 60e-6);
  const ProcessResult show = run_process(bin("rimuctl"), {"calibration", "show", "--state", state.string()});
  EXPECT_NE(show.out.find("in-plane scale"), std::string::npos) << show.out;
}

// A longitudinal axis on a road with slopes (sim-drive-longitudinal.json, seed 1: stops at 0,
// 0.31, −2.33, 0.68 and 0.99° elevation): the axial accelerometer, horizontal and unobservable
// from one tilt, is estimated from the stops' tilts (TiltedGravityFit). `rm.axial_acc_tilted`
// `now` removes it at once, and the free-inertial position drifts less for it; the default
// `next_start` keeps this run's outputs as they were (`held`), saves it, and the next start
// applies it from its first output. The fit off, and the same drive on a level road, leave it
// `unobservable`.
TEST(MovingVehicle, TheAxialAccelerometerOfAHorizontalAxisIsTakenFromStopsOnASlope) {
  TempDir d;
  auto simulate_longitudinal = [&](const std::string& name, const std::vector<std::string>& extra, int seed = 1) {
    std::vector<std::string> args = {"--config", examples + "sim-drive-longitudinal.json", "--seed", std::to_string(seed),
                                     "--out", d.file(name + ".bin"), "--truth", d.file(name + ".truth")};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult sim = run_process(bin("rimu-sim"), args);
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  };
  auto nav60 = [&](const std::string& run, const std::string& truth) {
    const ProcessResult ev = run_process(bin("rimuctl"), {"eval", "--nav", "--truth", d.file(truth + ".truth"), "--jsonl",
                                                          d.file(run + ".jsonl"), "--window", "30", "--json"});
    EXPECT_EQ(ev.exit_code, 0) << ev.err;
    return nlohmann::json::parse(ev.out)["rows"]["run"]["60"]["pos_h_m"]["rms"].get<double>();
  };
  simulate_longitudinal("slope", {});
  std::string first_line;
  std::getline(std::ifstream(d.file("slope.truth")) >> std::ws, first_line);
  const nlohmann::json header = nlohmann::json::parse(first_line);
  const double truth = header["config"]["sensor"]["acc"]["turn_on_bias_mg"][2].get<double>() * 9.80665e-3;
  ASSERT_GT(std::abs(truth), 0.02) << "a turn-on bias worth estimating";
  const std::string site = R"("site":{"latitude_deg":50.45,"axis_azimuth_deg":90},"rm":{"mode":"continuous")";
  const auto lines = replay_run(d, "slope", "{" + site + R"(,"axial_acc_tilted":"now"}})");
  EXPECT_TRUE(has_event(lines, "axial_acc_estimated"));
  const nlohmann::json last = last_status(lines);
  ASSERT_TRUE(last.contains("installation"));
  EXPECT_EQ(last["installation"].value("axial_acc", ""), "estimated") << last["installation"].dump();
  ASSERT_TRUE(last["bias"].contains("axial_acc")) << last["bias"].dump();
  const double estimate = last["bias"]["axial_acc"].get<double>();
  EXPECT_NEAR(estimate, truth, 0.4 * std::abs(truth)) << "the tilts' lever: σ ≈ 0.7 mg here";
  EXPECT_GT(last["installation"].value("axial_acc_standing_s", 0.0), 60.0);
  // The fit off: the axis stays unobservable and the position drifts more.
  std::filesystem::copy_file(d.file("slope.bin"), d.file("slope-off.bin"));
  const auto off = replay_run(d, "slope-off", "{" + site + R"(,"axial_acc_tilted":"off"}})");
  EXPECT_EQ(last_status(off)["installation"].value("axial_acc", ""), "unobservable");
  const double with = nav60("slope", "slope"), without = nav60("slope-off", "slope");
  EXPECT_LT(with, 0.9 * without) << "free-inertial position after 60 s [m]";
  std::printf("[ measure  ] axial acc %.3f mg (truth %.3f mg); nav position after 60 s %.1f m, %.1f m without\n",
              estimate / 9.80665e-3, truth / 9.80665e-3, with, without);
  // next_start (the default): held, the same estimate, the outputs those of the fit off;
  // saved, and applied by the next start (the same sensor on another drive) from the first.
  const std::filesystem::path state = state_dir(d);
  std::filesystem::copy_file(d.file("slope.bin"), d.file("slope-held.bin"));
  const auto held = replay_run(d, "slope-held", "{" + site + "}}", {"--state", state.string()});
  const nlohmann::json held_last = last_status(held);
  EXPECT_EQ(held_last["installation"].value("axial_acc", ""), "held") << held_last["installation"].dump();
  EXPECT_NEAR(held_last["installation"].value("axial_acc_next_start", 0.0), estimate, 1e-9);
  EXPECT_FALSE(held_last["bias"].contains("axial_acc")) << "not applied in this run";
  EXPECT_EQ(nav60("slope-held", "slope"), without);
  bool announced = false;
  for (const auto& j : held)
    announced |= j.value("event", "") == "axial_acc_estimated" && j.value("reason", "") == "for_next_start";
  EXPECT_TRUE(announced);
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(state / "calibration.json"));
  EXPECT_NEAR(saved.value("axial_acc_mps2", 0.0), estimate, 1e-9) << saved.dump();
  simulate_longitudinal("next", {}, 2);
  const auto next = replay_run(d, "next", "{" + site + "}}", {"--state", state.string()});
  bool first_rotating_applied = false, seen_rotating = false;
  for (const auto& j : next) {
    if (j.value("type", "") != "status" || j.value("state", "") != "rotating" || seen_rotating) continue;
    seen_rotating = true;
    first_rotating_applied = j["installation"].value("axial_acc", "") == "estimated" &&
                             std::abs(j["bias"].value("axial_acc", 0.0) - estimate) < 1e-9;
  }
  EXPECT_TRUE(first_rotating_applied);
  // A level road: every stop at the start's tilt, nothing to tell.
  simulate_longitudinal("level", {"--set", "vehicle.terrain=0"});
  const auto level = replay_run(d, "level", "{" + site + "}}");
  EXPECT_EQ(last_status(level)["installation"].value("axial_acc", ""), "unobservable");
  EXPECT_FALSE(has_event(level, "axial_acc_estimated"));
}

TEST(MovingVehicle, StateDirectoryKeepsTheInstallation) {
  TempDir d;
  const std::filesystem::path state = state_dir(d);
  simulate(d, "first", "drive", "lateral", 40.0, 4);
  const auto first = replay_run(d, "first", "{}", {"--state", state.string()});
  ASSERT_TRUE(std::filesystem::exists(state / "calibration.json"));
  const ProcessResult show = run_process(bin("rimuctl"), {"calibration", "show", "--state", state.string()});
  EXPECT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("gyro coupling"), std::string::npos) << show.out;
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(state / "calibration.json"));
  EXPECT_GT(saved["coupling_revs"].get<int>(), 4);
  EXPECT_EQ(saved["axial_scale_revs"].get<int>(), 8);
  // The magnet angles (sim-drive.json: reed.angle_error_deg 0, 0.3, −0.5, 0.2) hold through
  // the stops: with this axis along the vehicle's lateral axis the suspension's pitch after
  // each stop is a turn about the axis, and revolutions before the standstill was confirmed
  // moved them by 0.01–0.02° (g·0.01° = 0.17 mg of in-plane acc error).
  const double truth_deg[4] = {0.0, 90.3, 179.5, 270.2};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(saved["magnet_angles_deg"][k].get<double>(), truth_deg[k], 0.004) << "magnet " << k;
  // The next start (another drive of the same installation) applies it.
  simulate(d, "next", "drive", "lateral", 40.0, 5);
  const auto next = replay_run(d, "next", "{}", {"--state", state.string()});
  EXPECT_TRUE(has_event(next, "calibration_loaded"));
  // A corrupt file is reported and ignored: the run goes on, and learns afresh.
  std::ofstream(state / "calibration.json") << "{\"format\":\"rimu-calibration\",\"version\":1,\"magnets\":";
  const auto corrupt = replay_run(d, "next", "{}", {"--state", state.string()});
  EXPECT_TRUE(has_event(corrupt, "calibration_rejected"));
  EXPECT_FALSE(has_event(corrupt, "calibration_loaded"));
  EXPECT_TRUE(has_event(corrupt, "coupling_learned"));
  // Foreign: another magnet count in the config.
  const auto foreign = replay_run(d, "next", R"({"reed":{"magnets":2},"rm":{"points":2}})", {"--state", state.string()});
  EXPECT_FALSE(has_event(foreign, "calibration_loaded"));
  const ProcessResult reset = run_process(bin("rimuctl"), {"calibration", "reset", "--state", state.string()});
  EXPECT_EQ(reset.exit_code, 0) << reset.err;
  EXPECT_FALSE(std::filesystem::exists(state / "calibration.json"));
  EXPECT_EQ(run_process(bin("rimuctl"), {"calibration", "show", "--state", state.string()}).exit_code, 66);
  EXPECT_EQ(run_process(bin("rimud"), {"--replay", d.file("next.bin"), "--state", d.file("missing")}).exit_code, 66);
}

// First do no harm: on every profile, each estimate leaves the output no worse than the
// same run without it (same sensor draws), within what a single draw scatters. One test a
// profile, so that ctest runs them side by side.
struct HarmRun {
  const char* profile;
  const char* mounting;
};
class NoEstimateMakesTheOutputWorse : public testing::TestWithParam<HarmRun> {};

TEST_P(NoEstimateMakesTheOutputWorse, OnThisProfile) {
  TempDir d;
  const HarmRun r = GetParam();
  const struct {
    const char* name;
    const char* config;
  } without[] = {{"coupling", R"({"rm":{"coupling":"none"}})"},
                 {"axial_zupt", R"({"rm":{"axial_zupt":false}})"},
                 {"magnet_calibration", R"({"rm":{"magnet_calibration":false}})"},
                 {"axial_calibration", R"({"rm":{"axial_calibration":false}})"}};
  // Two drives (seeds 3, 4), each score the mean of the two: one draw's in-plane
  // acceleration error moves by ~0.01 mg with the detector's decisions (rough longitudinal,
  // seed 3: 0.031 mg with every estimate, 0.020 mg without the axial calibration).
  const std::string name = std::string(r.profile) + "-" + r.mounting;
  const auto mean_score = [&](const std::string& config, const std::string& tag) {
    Score m;
    for (const int seed : {3, 4}) {
      const std::string truth = name + "-" + std::to_string(seed);
      const std::string run = truth + tag;
      if (tag.empty()) {
        // 132 s of driving: the scored window ends 130 s after the standstill (evaluate()),
        // and what comes after it changes no output in it (causal simulation and replay;
        // with 140 s, drive/vertical's scores measured bit for bit the same).
        simulate(d, truth, r.profile, r.mounting, 40.0, seed, {}, 132.0);
      } else {
        std::filesystem::copy_file(d.file(truth + ".bin"), d.file(run + ".bin"));
      }
      replay_run(d, run, config);
      const Score s = evaluate(d, run, truth, 40.0);
      m.xy += 0.5 * s.xy;
      m.acc += 0.5 * s.acc;
      m.z += 0.5 * s.z;
    }
    return m;
  };
  const Score with = mean_score("{}", "");
  EXPECT_LT(with.xy, 3.0 * 0.121 * std::sqrt(120.0 / 300.0)) << name;  // the target, scaled to 120 s
  EXPECT_LT(with.acc, 0.2) << name;
  for (const auto& w : without) {
    const Score off = mean_score(w.config, std::string("-no-") + w.name);
    EXPECT_LE(with.xy, off.xy + 0.03) << name << " without " << w.name;
    EXPECT_LE(with.acc, off.acc + 0.01) << name << " without " << w.name;
    EXPECT_LE(with.z, off.z + 0.3) << name << " without " << w.name;
  }
}

INSTANTIATE_TEST_SUITE_P(MovingVehicle, NoEstimateMakesTheOutputWorse,
                         testing::Values(HarmRun{"none", "vertical"}, HarmRun{"gentle", "lateral"},
                                         HarmRun{"drive", "vertical"}, HarmRun{"rough", "longitudinal"}),
                         [](const testing::TestParamInfo<HarmRun>& i) {
                           return std::string(i.param.profile) + "_" + i.param.mounting;
                         });

}  // namespace
}  // namespace rimu::test
