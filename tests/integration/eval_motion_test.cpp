// rimuctl eval on a moving body (METHOD.md "On a moving vehicle": the yardstick compares
// each output with the truth's own integral over the same span). A short driving run of
// rimu-sim --truth (explicit segments on the `drive` profile: road, vibration, turns, a stop
// at a light, a stop at the end) is turned into "perfect" imu JSON lines built from the
// truth itself (increments = the truth's integrals over 0.6 s intervals, rm:true), with a
// gap in the window; eval must score it zero on every axis. Variants: a known gyro bias
// (ε, ΔV, ΔS exactly Eq. 3), the realised white noise added (ε = the noise column, nothing
// beyond it), a perfect and a late standstill detector, --after-motion, and the axial drift
// reference moving to the last axial_bias_updated standstill before the window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/units.hpp"
#include "tests/support/run_process.hpp"
#include "tests/support/shared_files.hpp"

namespace rimu::test {
namespace {

constexpr double deg = deg_to_rad;
constexpr double interval_s = 0.6;
constexpr int per_interval = 60;  // samples at 100 Hz
constexpr double after_motion_s = 5.0;
constexpr double T = 80.0;

struct Sample {
  double t;
  double w[3], f[3], nw[3], nf[3];
  double dth[3], dv[3];  ///< the exact increments over (t − h, t]
  bool standing;
};

/// One simulated driving run, shared by the tests (deterministic: fixed seed and route): made
/// once per build (shared_files) — the stream, its truth and the truth's samples as read
/// here, kept as raw bytes — and read by each test's process.
class EvalMotion : public ::testing::Test {
 protected:
  // 30 s locked, 2 s spin-up, 20 s standstill: the vehicle drives from t0 + 52 s: accelerate,
  // turn, brake to a stop at a light and stand, drive off in a turn, cruise, then brake to a
  // stop and stand to the end.
  static constexpr const char* drive_json = R"({"duration_s": 150, "sensor": {"rate_hz": 100},
              "platform": {"locked_s": 30, "ramp_s": 2, "rate_dps": 150, "mount_tilt_deg": 0.25},
              "vehicle": {"profile": "drive", "mounting": "lateral", "standstill_s": 20,
                "segments": [
                  {"duration_s": 15, "accel_mps2": 2.0, "yaw_rate_dps": 0},
                  {"duration_s": 10, "accel_mps2": 0, "yaw_rate_dps": 12},
                  {"duration_s": 25, "accel_mps2": -3, "yaw_rate_dps": 0, "stop": true},
                  {"duration_s": 15, "accel_mps2": 1.5, "yaw_rate_dps": -8},
                  {"duration_s": 10, "accel_mps2": 0, "yaw_rate_dps": 0}]}})";

  /// rimu-sim into `d`, then its truth's samples into d/samples.bin.
  static std::string make_drive(const std::filesystem::path& d) {
    const std::string cfg = (d / "drive.json").string();
    std::ofstream(cfg) << drive_json;
    const std::string truth = (d / "drive.truth.jsonl").string();
    const ProcessResult sim =
        run_process(bin("rimu-sim"), {"--config", cfg, "--seed", "7", "--out", (d / "drive.bin").string(), "--truth", truth});
    if (sim.exit_code != 0) return "rimu-sim: " + sim.err;
    std::vector<Sample> v;
    std::ifstream in(truth);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(R"({"type":"sample")", 0) != 0) continue;
      const nlohmann::json j = nlohmann::json::parse(line);
      Sample s{};
      s.t = j["t"].get<double>();
      for (int k = 0; k < 3; ++k) {
        s.w[k] = j["w"][k].get<double>();
        s.f[k] = j["f"][k].get<double>();
        s.nw[k] = j["nw"][k].get<double>();
        s.nf[k] = j["nf"][k].get<double>();
        s.dth[k] = j["dth"][k].get<double>();
        s.dv[k] = j["dv"][k].get<double>();
      }
      s.standing = j["standing"].get<bool>();
      v.push_back(s);
    }
    std::ofstream out(d / "samples.bin", std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(Sample)));
    return out ? "" : "cannot write samples.bin";
  }

  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const SharedFiles drive =
        shared_files("eval-motion", {drive_json, "--seed 7", "samples " + std::to_string(sizeof(Sample))}, make_drive);
    ASSERT_TRUE(drive.error.empty()) << drive.error;
    shared_ = new std::filesystem::path(drive.dir);
    const std::string bytes = read_file((drive.dir / "samples.bin").string());
    ASSERT_EQ(bytes.size() % sizeof(Sample), 0u);
    samples_->resize(bytes.size() / sizeof(Sample));
    std::memcpy(samples_->data(), bytes.data(), bytes.size());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
    delete shared_;
    shared_ = nullptr;
  }

  static const std::vector<Sample>& samples() { return *samples_; }
  static std::string truth() { return (*shared_ / "drive.truth.jsonl").string(); }
  /// A file of this test's own.
  static std::string file(const std::string& name) { return dir_->file(name); }

  static double first_moving() {
    for (const Sample& s : samples())
      if (!s.standing) return s.t;
    return NAN;
  }

  struct Imu {
    double t0, t1;
    double dth[3], dv[3];
  };

  /// The truth's own increments over consecutive 0.6 s intervals (the sums of its exact
  /// per-sample increments dth, dv, the boundaries on samples), optionally with the realised
  /// white noise and a constant gyro bias; intervals whose start lies in [gap0, gap1) are
  /// left out.
  static std::vector<Imu> perfect(bool with_noise, const double gyro_bias[3], double gap0, double gap1) {
    std::vector<Imu> out;
    const auto& s = samples();
    for (std::size_t i0 = 0; i0 + per_interval < s.size(); i0 += per_interval) {
      const std::size_t i1 = i0 + per_interval;
      Imu r{s[i0].t, s[i1].t, {0, 0, 0}, {0, 0, 0}};
      for (std::size_t i = i0 + 1; i <= i1; ++i) {
        for (int k = 0; k < 3; ++k) {
          r.dth[k] += s[i].dth[k];
          r.dv[k] += s[i].dv[k];
        }
      }
      for (int k = 0; k < 3; ++k) {
        if (with_noise) {
          r.dth[k] += s[i1].nw[k] - s[i0].nw[k];
          r.dv[k] += s[i1].nf[k] - s[i0].nf[k];
        }
        r.dth[k] += gyro_bias[k] * (r.t1 - r.t0);
      }
      if (r.t0 >= gap0 && r.t0 < gap1) continue;
      out.push_back(r);
    }
    return out;
  }

  /// Writes imu lines and the given event lines (in time order with the imu lines).
  static std::string write_run(const std::string& name, const std::vector<Imu>& imu,
                               std::vector<std::pair<double, std::string>> events) {
    const std::string path = file(name);
    std::ofstream f(path);
    char buf[1024];
    std::size_t e = 0;
    std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t n = 0; n < imu.size(); ++n) {
      const Imu& r = imu[n];
      for (; e < events.size() && events[e].first <= r.t1; ++e) f << events[e].second << "\n";
      std::snprintf(buf, sizeof buf,
                    R"({"type":"imu","v":1,"seq":%zu,"t":%.17g,"dt":%.17g,"dv":[%.17g,%.17g,%.17g],)"
                    R"("dth":[%.17g,%.17g,%.17g],"acc":[0,0,0],"gyr":[0,0,0],"mode":"increment","rm":true})",
                    n, r.t1, r.t1 - r.t0, r.dv[0], r.dv[1], r.dv[2], r.dth[0], r.dth[1], r.dth[2]);
      f << buf << "\n";
    }
    for (; e < events.size(); ++e) f << events[e].second << "\n";
    return path;
  }

  static std::string vehicle_event(double t, bool moving) {
    char buf[200];
    std::snprintf(buf, sizeof buf, R"({"type":"event","v":1,"t":%.17g,"event":"%s","detail":"test"})", t,
                  moving ? "vehicle_moving" : "vehicle_standing");
    return buf;
  }

  /// The detector's events: the truth's transitions, each `delay` seconds late.
  static std::vector<std::pair<double, std::string>> detector(double delay) {
    std::vector<std::pair<double, std::string>> ev;
    const auto& s = samples();
    ev.emplace_back(s.front().t, vehicle_event(s.front().t, !s.front().standing));
    for (std::size_t i = 1; i < s.size(); ++i)
      if (s[i].standing != s[i - 1].standing) ev.emplace_back(s[i].t + delay, vehicle_event(s[i].t + delay, !s[i].standing));
    return ev;
  }

  static nlohmann::json eval(const std::string& jsonl, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"eval", "--jsonl", jsonl, "--truth", truth(), "--at", "80", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult ev = run_process(bin("rimuctl"), args);
    EXPECT_EQ(ev.exit_code, 0) << ev.err;
    return nlohmann::json::parse(ev.out.empty() ? "{}" : ev.out);
  }

  static inline TempDir* dir_ = nullptr;
  static inline std::filesystem::path* shared_ = nullptr;
  static inline std::vector<Sample>* samples_ = new std::vector<Sample>();
};

const char* axes[3] = {"x", "y", "z"};
const double no_bias[3] = {0, 0, 0};

TEST_F(EvalMotion, TheDriveReallyMovesAndStopsInTheWindow) {
  ASSERT_GT(samples().size(), 14000u);
  const double fm = first_moving();
  ASSERT_TRUE(std::isfinite(fm));
  EXPECT_NEAR(fm - samples().front().t, 52.0, 0.05);
  // Inside the window [fm + 5, fm + 85]: the vehicle turns (|ω| well above the Earth's
  // rate), accelerates, and stands at the light for a while.
  double w_max = 0, f_dev = 0, standing_s = 0;
  for (std::size_t i = 0; i + 1 < samples().size(); ++i) {
    const Sample& s = samples()[i];
    if (s.t < fm + after_motion_s || s.t >= fm + after_motion_s + T) continue;
    w_max = std::max(w_max, std::hypot(s.w[0], s.w[1], s.w[2]));
    f_dev = std::max(f_dev, std::abs(std::hypot(s.f[0], s.f[1], s.f[2]) - standard_gravity));
    if (s.standing) standing_s += samples()[i + 1].t - s.t;
  }
  EXPECT_GT(w_max, 5 * deg);
  EXPECT_GT(f_dev, 0.5);
  EXPECT_GT(standing_s, 5.0);
  EXPECT_LT(standing_s, 30.0);
}

TEST_F(EvalMotion, PerfectOutputWithAGapScoresZero) {
  // A 3 s gap (5 outputs missing) in the middle of the motion: the truth must be integrated
  // over the outputs' own intervals, not over the window's span (which would add the body's
  // whole rotation and velocity change in the gap to the error).
  const double fm = first_moving();
  const std::string path = write_run("perfect.jsonl", perfect(false, no_bias, fm + 20.0, fm + 23.0), detector(0));
  const nlohmann::json j = eval(path, {"--after-motion", "5"});
  ASSERT_TRUE(j.contains("axes"));
  EXPECT_GT(j["outputs"].get<int>(), 120);
  EXPECT_NEAR(j["to"].get<double>() - j["from"].get<double>(), T, interval_s);
  EXPECT_NEAR(j["covered_s"].get<double>(), j["to"].get<double>() - j["from"].get<double>() - 3.0, 0.61);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(axes[k]);
    const auto& a = j["axes"][axes[k]];
    EXPECT_NEAR(a["eps_deg"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(a["dv_m_s"].get<double>(), 0.0, 1e-7);
    EXPECT_NEAR(a["ds_km"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(a["acc_err_mg"].get<double>(), 0.0, 1e-9);
  }
  EXPECT_NEAR(j["acc_inplane_mg"].get<double>(), 0.0, 1e-9);
  // The perfect detector.
  for (const char* span : {"run", "window"}) {
    SCOPED_TRACE(span);
    const auto& d = j["detector"][span];
    EXPECT_EQ(d["missed_standstill_s"].get<double>(), 0.0);
    EXPECT_EQ(d["false_standstill_s"].get<double>(), 0.0);
    EXPECT_EQ(d["missed_standstill_n"].get<int>() + d["false_standstill_n"].get<int>(), 0);
    EXPECT_EQ(d["undecided_s"].get<double>(), 0.0);
    EXPECT_GT(d["truth_standing_s"].get<double>(), 5.0);
    EXPECT_GT(d["truth_moving_s"].get<double>(), 40.0);
  }
}

TEST_F(EvalMotion, AKnownGyroBiasScoresEquation3) {
  const double b[3] = {0.01 * deg, -0.02 * deg, 0.005 * deg};
  const std::string path = write_run("biased.jsonl", perfect(false, b, 0, 0), {});
  const nlohmann::json j = eval(path, {"--after-motion", "5"});
  ASSERT_TRUE(j.contains("axes"));
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(axes[k]);
    const auto& a = j["axes"][axes[k]];
    EXPECT_NEAR(a["eps_deg"].get<double>(), b[k] * T / deg, 1e-9);
    EXPECT_NEAR(a["dv_m_s"].get<double>(), b[k] * 9.81 * T * T / 2, 1e-7);
    EXPECT_NEAR(a["ds_km"].get<double>(), b[k] * 9.81 * T * T * T / 6 / 1000, 1e-9);
    EXPECT_NEAR(a["acc_err_mg"].get<double>(), 0.0, 1e-9);
  }
  // Without events there is no detector score.
  EXPECT_FALSE(j.contains("detector"));
}

TEST_F(EvalMotion, TheRealisedNoiseColumnTakesTheNoiseOut) {
  const std::string path = write_run("noisy.jsonl", perfect(true, no_bias, 0, 0), {});
  const nlohmann::json j = eval(path, {"--after-motion", "5"});
  ASSERT_TRUE(j.contains("axes"));
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(axes[k]);
    const auto& a = j["axes"][axes[k]];
    EXPECT_GT(std::abs(a["eps_deg"].get<double>()), 1e-4);  // a real draw: 0.06° rms at 80 s
    EXPECT_NEAR(a["eps_deg"].get<double>(), a["eps_noise_deg"].get<double>(), 1e-9);
    EXPECT_NEAR(a["eps_excess_deg"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(a["eps_excess_over_floor"].get<double>(), 0.0, 1e-8);
    EXPECT_NEAR(a["dv_m_s"].get<double>(), a["dv_noise_m_s"].get<double>(), 1e-7);
  }
  EXPECT_GT(j["acc_inplane_mg"].get<double>(), 0.0);
}

TEST_F(EvalMotion, ALateDetectorIsScoredPerKind) {
  // Every transition 1.5 s late: after each start the detector still says "standing"
  // (a false standstill), after each stop it still says "moving" (a missed standstill).
  const double delay = 1.5;
  const std::string path = write_run("late.jsonl", perfect(false, no_bias, 0, 0), detector(delay));
  const nlohmann::json j = eval(path, {"--after-motion", "5"});
  ASSERT_TRUE(j.contains("detector"));
  // Each transition leaves [t, t + delay] wrong; a span counts what of it falls inside.
  struct Kind {
    int n = 0;
    double s = 0;
  };
  auto expect = [&](double a, double b, Kind& missed, Kind& wrong) {
    for (std::size_t i = 1; i < samples().size(); ++i) {
      const Sample& s = samples()[i];
      if (s.standing == samples()[i - 1].standing) continue;
      const double overlap = std::min(b, s.t + delay) - std::max(a, s.t);
      if (overlap <= 1e-9) continue;
      Kind& kind = s.standing ? missed : wrong;
      ++kind.n;
      kind.s += overlap;
    }
  };
  const double run_end = samples()[(samples().size() - 1) / per_interval * per_interval].t;
  Kind missed, wrong, w_missed, w_wrong;
  expect(samples().front().t, run_end, missed, wrong);
  expect(j["from"].get<double>(), j["to"].get<double>(), w_missed, w_wrong);
  ASSERT_GE(wrong.n, 2);   // off at 52 s and again after the light
  ASSERT_GE(missed.n, 2);  // at the light and at the end
  ASSERT_GE(w_missed.n + w_wrong.n, 2);  // the stop at the light and the drive-off are in the window
  for (const auto& [span, m, w] : {std::tuple{"run", missed, wrong}, std::tuple{"window", w_missed, w_wrong}}) {
    SCOPED_TRACE(span);
    const auto& d = j["detector"][span];
    EXPECT_EQ(d["missed_standstill_n"].get<int>(), m.n);
    EXPECT_EQ(d["false_standstill_n"].get<int>(), w.n);
    EXPECT_NEAR(d["missed_standstill_s"].get<double>(), m.s, 1e-6);
    EXPECT_NEAR(d["false_standstill_s"].get<double>(), w.s, 1e-6);
  }
}

TEST_F(EvalMotion, AfterMotionStartsTheWindowAfterTheFirstMovingSample) {
  const std::string path = write_run("plain.jsonl", perfect(false, no_bias, 0, 0), {});
  const double fm = first_moving();
  for (const double s : {0.0, 5.0, 12.3}) {
    const nlohmann::json j = eval(path, {"--after-motion", std::to_string(s)});
    ASSERT_TRUE(j.contains("from"));
    EXPECT_NEAR(j["vehicle_first_moving"].get<double>(), fm, 1e-9);
    EXPECT_GE(j["from"].get<double>(), fm + s - 1e-6) << s;
    EXPECT_LT(j["from"].get<double>(), fm + s + interval_s) << s;
  }
  // --from and --after-motion exclude each other; --after-motion needs a truth.
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--jsonl", path, "--truth", truth(), "--from", "10",
                                         "--after-motion", "5"}).exit_code, 64);
  EXPECT_EQ(run_process(bin("rimuctl"), {"eval", "--jsonl", path, "--static", "--after-motion", "5"}).exit_code, 64);
}

TEST_F(EvalMotion, AxialDriftIsMeasuredSinceTheLastStandstillRefreshBeforeTheWindow) {
  const double t0 = samples().front().t, fm = first_moving();
  char cal[300], upd1[300], upd2[300];
  std::snprintf(cal, sizeof cal, R"({"type":"event","v":1,"t":%.6f,"event":"axial_calibrated","window":[%.6f,%.6f]})",
                t0 + 50.0, t0 + 31.5, t0 + 50.0);
  std::snprintf(upd1, sizeof upd1,
                R"({"type":"event","v":1,"t":%.6f,"event":"axial_bias_updated","axial_bias":0.0003,"change":1e-5,"standing_s":12.5})",
                fm - 1.0);
  // A refresh inside the window (at the light) does not count for it.
  std::snprintf(upd2, sizeof upd2,
                R"({"type":"event","v":1,"t":%.6f,"event":"axial_bias_updated","axial_bias":0.0003,"change":1e-5,"standing_s":8})",
                fm + 45.0);
  const auto imu = perfect(false, no_bias, 0, 0);
  {
    const nlohmann::json j = eval(write_run("cal.jsonl", imu, {{t0 + 50.0, cal}}), {"--after-motion", "5"});
    ASSERT_TRUE(j.contains("z_drift_ref"));
    EXPECT_NEAR(j["z_drift_ref"][0].get<double>(), t0 + 31.5, 1e-5);
    EXPECT_NEAR(j["z_drift_ref"][1].get<double>(), t0 + 50.0, 1e-5);
  }
  const nlohmann::json j = eval(write_run("zupt.jsonl", imu, {{t0 + 50.0, cal}, {fm - 1.0, upd1}, {fm + 45.0, upd2}}),
                                {"--after-motion", "5"});
  ASSERT_TRUE(j.contains("z_drift_ref"));
  EXPECT_NEAR(j["z_drift_ref"][0].get<double>(), fm - 1.0 - 12.5, 1e-5);
  EXPECT_NEAR(j["z_drift_ref"][1].get<double>(), fm - 1.0, 1e-5);
  EXPECT_EQ(j["axial_bias_updates"].get<int>(), 2);
  // The drift figure changes with the reference (the Gauss–Markov bias wanders).
  const nlohmann::json jc = eval(file("cal.jsonl"), {"--after-motion", "5"});
  EXPECT_NE(j["axes"]["z"]["eps_drift_deg"].get<double>(), jc["axes"]["z"]["eps_drift_deg"].get<double>());
}

}  // namespace
}  // namespace rimu::test
