// `continuous` on a moving vehicle through the real binaries (rimu-sim drive → rimud
// --replay), judged per sample against the truth as a strapdown integrator would take it:
// the axial channel without lag, the in-plane channels rotated with the platform model's
// angle, both at the sensor's white noise; the rate profile kept in calibration.json; a
// speed change seen by the model's check (issue 18 items 1–2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/integration/json_lines.hpp"
#include "tests/support/run_process.hpp"

namespace rimu::test {
namespace {

const std::string continuous_examples = std::string(RIMU_SOURCE_DIR) + "/config/examples/";
constexpr double kContinuousDeg = 3.14159265358979323846 / 180.0;

/// 30 s locked, 2 s spin-up, 25 s standing (the profile: 4 revolutions once the magnets are
/// known), then `drive_s` of the drive profile.
void simulate(const TempDir& d, const std::string& mounting, int seed, double drive_s,
              const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"--config", continuous_examples + "sim-drive.json", "--set", "vehicle.mounting=" + mounting,
                                   "--set", "vehicle.standstill_s=25", "--set",
                                   "duration_s=" + std::to_string(57.0 + drive_s), "--seed", std::to_string(seed),
                                   "--out", d.file("s.bin"), "--truth", d.file("s.truth")};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult sim = run_process(bin("rimu-sim"), args);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
}

std::vector<nlohmann::json> replay(const TempDir& d, const std::vector<std::string>& extra = {},
                                   const std::string& device = "{}") {
  std::ofstream(d.file("c.json")) << R"({"rm":{"mode":"continuous"},"site":{"latitude_deg":50.45},"device":)" << device
                                  << "}";
  std::vector<std::string> args = {"--config", d.file("c.json"), "--replay", d.file("s.bin"), "--jsonl", d.file("o.jsonl")};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = run_process(bin("rimud"), args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json_lines(read_file(d.file("o.jsonl")));
}

/// Per-sample errors of the rm:true outputs against the truth while the vehicle moves.
struct Errors {
  int n = 0;
  double gz2 = 0, gxy2 = 0, axy2 = 0;  ///< sums of squares: axial rate, in-plane rates, in-plane acc
  double lag_num = 0, lag_den = 0;     ///< regression of the axial error on the truth's ω̇_z
  double rms_gz() const { return std::sqrt(gz2 / n); }
  double rms_gxy() const { return std::sqrt(gxy2 / (2 * n)); }
  double rms_axy() const { return std::sqrt(axy2 / (2 * n)); }
  /// The lag τ of the axial output behind the truth: error ≈ −τ·ω̇_z.
  double lag_s() const { return -lag_num / lag_den; }
};
Errors moving_errors(const TempDir& d, const std::vector<nlohmann::json>& out) {
  std::map<long long, nlohmann::json> truth;  // by t in 0.1 ms
  std::ifstream in(d.file("s.truth"));
  for (std::string l; std::getline(in, l);) {
    nlohmann::json j = nlohmann::json::parse(l);
    if (j.value("type", "") != "sample") continue;
    const long long key = std::llround(j["t"].get<double>() * 1e4);
    truth[key] = std::move(j);
  }
  Errors e;
  // The MTi-1's samples (sensor.sampling: mean, the default) are interval means: each output
  // is judged against the truth's own interval mean dth/h, dv/h over (t − h, t].
  double prev_w = NAN, prev_t = NAN;
  for (const nlohmann::json& o : of_type(out, "imu")) {
    const auto it = truth.find(std::llround(o["t"].get<double>() * 1e4));
    if (it == truth.end()) continue;
    const nlohmann::json& tr = it->second;
    const double t = tr["t"];
    const double h = std::isfinite(prev_t) ? t - prev_t : NAN;
    const double wz = tr["dth"][2].get<double>() / h;
    const double wdot = std::isfinite(prev_w) ? (wz - prev_w) / h : 0.0;
    prev_w = wz;
    prev_t = t;
    if (!std::isfinite(h) || !o.value("rm", false) || tr.value("standing", true) || !o.contains("gyr") ||
        !o.contains("acc"))
      continue;
    const double ez = o["gyr"][2].get<double>() - wz;
    ++e.n;
    e.gz2 += ez * ez;
    for (int k = 0; k < 2; ++k) {
      const double g = o["gyr"][k].get<double>() - tr["dth"][k].get<double>() / h;
      const double a = o["acc"][k].get<double>() - tr["dv"][k].get<double>() / h;
      e.gxy2 += g * g;
      e.axy2 += a * a;
    }
    e.lag_num += ez * wdot;
    e.lag_den += wdot * wdot;
  }
  return e;
}

// The white noise of one 100 Hz sample (MTi-1 densities, sim-drive.json).
constexpr double kGyroSample = 0.007 * kContinuousDeg * 10.0;  // rad/s
constexpr double kAccSample = 120e-6 * 9.80665 * 10.0;  // m/s²

class ContinuousWhileDriving : public ::testing::TestWithParam<std::string> {};

TEST_P(ContinuousWhileDriving, AtTheWhiteNoiseWithoutLag) {
  // "MOUNTING" reads Acceleration / RateOfTurn, "MOUNTING increments" DeltaQ / DeltaV (the
  // device's own increments, DeltaV in the interval's end frame).
  const std::string name = GetParam();
  const bool increments = name.find(" increments") != std::string::npos;
  TempDir d;
  simulate(d, name.substr(0, name.find(' ')), 11, 90.0,
           increments ? std::vector<std::string>{"--set", R"(output.items=["PacketCounter","SampleTimeFine","DeltaV","DeltaQ","StatusWord"])"}
                      : std::vector<std::string>{});
  const std::vector<nlohmann::json> out = replay(d, {}, increments ? R"({"inertial":"increments"})" : "{}");
  const Errors e = moving_errors(d, out);
  ASSERT_GT(e.n, 5000);
  std::printf("[ measure  ] %s: axial %.3f, in-plane rates %.3f, in-plane acc %.3f × the white noise; lag %.2f ms\n",
              GetParam().c_str(), e.rms_gz() / kGyroSample, e.rms_gxy() / kGyroSample, e.rms_axy() / kAccSample,
              e.lag_s() * 1e3);
  // Measured (seed 11, interval means; vertical / lateral / lateral increments): axial 1.10 /
  // 1.12 / 1.12× (with the axial bias left), in-plane rates 1.00×, in-plane acc 1.01 / 1.07 /
  // 1.07× the noise, lag 0.01 / 0.05 / 0.05 ms (point samples, before issue 19: 1.07 / 1.09×,
  // 0.99×, 1.00 / 1.06×, 0.03 / 0.08 ms); the gyro-extrapolated phase of before had the axial
  // channel lag the yaw by ≈ 0.6 s (issue 18).
  EXPECT_LT(e.rms_gz(), 1.15 * kGyroSample);
  EXPECT_LT(e.rms_gxy(), 1.15 * kGyroSample);
  EXPECT_LT(e.rms_axy(), 1.2 * kAccSample);
  EXPECT_LT(std::abs(e.lag_s()), 0.002) << "the axial output follows the vehicle's rate";
  // The model learned its profile before the vehicle drove, and its check stayed quiet.
  bool learned = false;
  for (const nlohmann::json& ev : of_type(out, "event")) {
    if (ev["event"] == "profile_learned") learned = true;
    if (ev["event"] == "rm_degraded") {
      EXPECT_NE(ev.value("reason", ""), "platform_misfit") << ev.dump();
    }
  }
  EXPECT_TRUE(learned);
}

INSTANTIATE_TEST_SUITE_P(Continuous, ContinuousWhileDriving,
                         ::testing::Values("vertical", "lateral", "lateral increments"));

TEST(Continuous, TheRateProfileIsKeptAndLoaded) {
  TempDir d;
  simulate(d, "vertical", 12, 10.0);
  std::filesystem::create_directories(d.file("state"));
  replay(d, {"--state", d.file("state")});
  const nlohmann::json cal = nlohmann::json::parse(read_file(d.file("state/calibration.json")));
  ASSERT_GE(cal["profile_revs"].get<int>(), 4);
  ASSERT_EQ(cal["rate_profile"].size(), 16u);
  // sim-drive.json's ripple: 2 % on the first harmonic (sin θ, phase 0), nothing above it.
  EXPECT_NEAR(cal["rate_profile"][0].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(cal["rate_profile"][1].get<double>(), 0.02, 1e-3);
  for (std::size_t i = 2; i < 16; ++i) EXPECT_NEAR(cal["rate_profile"][i].get<double>(), 0.0, 1e-3) << i;
  // Loaded at the next start: the first status after rm_active already has the profile.
  const std::vector<nlohmann::json> again = replay(d, {"--state", d.file("state")});
  bool active = false, checked = false;
  // The spin-up's own prediction errors (the rotator accelerating) are no misfit of the
  // saved profile: no false `platform_misfit`, and the profile is kept, not relearned.
  for (const nlohmann::json& ev : of_type(again, "event"))
    EXPECT_NE(ev.value("reason", ""), "platform_misfit") << ev.dump();
  const std::vector<nlohmann::json> statuses = of_type(again, "status");
  ASSERT_FALSE(statuses.empty());
  EXPECT_GE(statuses.back()["installation"].value("profile_revs", 0), cal["profile_revs"].get<int>());
  for (const nlohmann::json& m : again) {
    if (m.value("type", "") == "event" && m["event"] == "rm_active") active = true;
    if (active && m.value("type", "") == "status") {
      EXPECT_GE(m["installation"].value("profile_revs", 0), 4) << m.dump();
      checked = true;
      break;
    }
  }
  EXPECT_TRUE(checked);
}

TEST(Continuous, ASpeedChangeDegradesTheQualityUntilTheModelFitsAgain) {
  TempDir d;
  const ProcessResult sim = run_process(
      bin("rimu-sim"), {"--config", continuous_examples + "sim-drive.json", "--set", "vehicle.profile=none", "--set",
                        "platform.changes=[{\"at_s\":70,\"rate_dps\":120}]", "--set", "duration_s=100", "--seed", "13",
                        "--out", d.file("s.bin"), "--truth", d.file("s.truth")});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::vector<nlohmann::json> out = replay(d);
  double misfit_at = -1, good_again = -1;
  for (const nlohmann::json& ev : of_type(out, "event")) {
    if (ev["event"] == "rm_degraded" && ev.value("reason", "") == "platform_misfit") misfit_at = ev["t"];
    if (ev["event"] == "rm_good" && misfit_at > 0 && good_again < 0) good_again = ev["t"];
  }
  EXPECT_GT(misfit_at, 70.0);
  EXPECT_LT(misfit_at, 73.0);
  EXPECT_GT(good_again, misfit_at);
  EXPECT_LT(good_again, 85.0);
}

}  // namespace
}  // namespace rimu::test
