// rimuctl eval — the Eq. (3) table of a run (INTERFACES.md "rimuctl eval").
//
// The run is the `imu` messages of `rimud --replay` (JSON lines); core/eval/run_evaluation
// scores it (its error over the window: the sum of its increments minus the truth's
// integral over the outputs' own intervals, then Eq. (3) at T). With --truth the truth is
// rimu-sim's body-frame f and ω (and the realised white noise, so the table can say how
// much of ε is the noise draw; and the vehicle's standing flag, against which rimud's
// vehicle_moving / vehicle_standing events are scored); with
// --static the vehicle is taken as still: ω = 0 (the paper's assumption that a MEMS gyro
// does not see the Earth rate) and f = the mean output over the first 10 s (the paper's
// initial alignment).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/eval/block_error.hpp"
#include "core/eval/error_growth.hpp"
#include "core/eval/run_evaluation.hpp"
#include "core/eval/standstill_score.hpp"
#include "core/eval/variance_check.hpp"
#include "core/units.hpp"
#include "daemon/exit_status.hpp"
#include "config/cli_app.hpp"
#include "tools/cli/number_option.hpp"
#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/eval_nav.hpp"
#include "tools/rimuctl/eval_plot.hpp"
#include "tools/rimuctl/jsonl.hpp"

namespace rimu::ctl {
namespace {

constexpr double mti1_gyro_noise = 0.007 * deg_to_rad;       // rad/s/√Hz (paper Table 1)
constexpr double mti1_acc_noise = 120e-6 * standard_gravity;  // m/s²/√Hz

struct EvalOptions {
  std::string jsonl, truth, baseline, plot;
  bool is_static = false, json = false;
  double at = 300.0;
  std::optional<double> from, after_motion;
  std::optional<double> gyro_noise, acc_noise;
  bool nav = false;  ///< the navigation yardstick instead (eval_nav.hpp)
  bool aided = false;
  double aided_for = 120.0;
  double window = 30.0;
  int floor_draws = 3;
  double block = 2.0;  ///< the blocks of the errors that follow the motion [s]
};

Eigen::Vector3d vec3(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3) return Eigen::Vector3d::Constant(NAN);
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

std::optional<eval::AxialWindow> parse_axial_window(const nlohmann::json& j) {
  if (j.value("event", "") != "axial_calibrated") return std::nullopt;
  const auto it = j.find("window");
  if (it == j.end() || !it->is_array() || it->size() != 2 || !(*it)[0].is_number() || !(*it)[1].is_number())
    return std::nullopt;
  eval::AxialWindow w{(*it)[0].get<double>(), (*it)[1].get<double>()};
  if (!(w.t1 > w.t0)) return std::nullopt;
  return w;
}

double number_or_nan(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

void read_event(const nlohmann::json& j, eval::RunEvents& ev) {
  const std::string name = j.value("event", "");
  const double t = number_or_nan(j, "t");
  if (name == "axial_calibrated") {
    if (!ev.axial) ev.axial = parse_axial_window(j);
  } else if (name == "axial_bias_updated") {
    const double s = number_or_nan(j, "standing_s");
    if (std::isfinite(t) && std::isfinite(s) && s > 0) ev.refreshes.push_back({t, s});
  } else if ((name == "vehicle_moving" || name == "vehicle_standing") && std::isfinite(t)) {
    ev.vehicle.set(t, name == "vehicle_moving" ? eval::Motion::moving : eval::Motion::standing);
    ev.has_vehicle = true;
  }
}

bool load_run(const std::string& path, std::vector<eval::RunOutput>& out, std::string& err,
              eval::RunEvents* events = nullptr) {
  return for_each_json_line(path, [&](const nlohmann::json& j) {
    if (events && j.value("type", "") == "event") read_event(j, *events);
    if (j.value("type", "") != "imu") return;
    eval::RunOutput r;
    r.t = number_or_nan(j, "t");
    r.dt = number_or_nan(j, "dt");
    r.dv = vec3(j.value("dv", nlohmann::json()));
    r.dth = vec3(j.value("dth", nlohmann::json()));
    r.rm = j.value("rm", false);
    if (j.contains("dth_var") && j.contains("dv_var")) {
      r.dth_var = vec3(j["dth_var"]);
      r.dv_var = vec3(j["dv_var"]);
      r.has_var = r.dth_var.allFinite() && r.dv_var.allFinite();
    }
    if (std::isfinite(r.t) && std::isfinite(r.dt) && r.dv.allFinite() && r.dth.allFinite()) out.push_back(r);
  }, err);
}

std::optional<double> find_number(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return std::nullopt;
    p = &(*p)[k];
  }
  if (!p->is_number()) return std::nullopt;
  return p->get<double>();
}

bool load_truth(const std::string& path, eval::Truth& truth, std::string& err) {
  struct {
    bool any = false;
    Eigen::Vector3d th = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  } increments;
  return for_each_json_line(path, [&](const nlohmann::json& j) {
    const std::string type = j.value("type", "");
    if (type == "sample") {
      const double t = number_or_nan(j, "t");
      // The exact increments over each sample's interval (dth, dv) when the truth has them:
      // a run of interval means is judged against what really happened over each interval,
      // not against a trapezoid of point values (which a vibration within it would fool).
      const Eigen::Vector3d dth = vec3(j.value("dth", nlohmann::json())), dv = vec3(j.value("dv", nlohmann::json()));
      if (dth.allFinite() && dv.allFinite() && (truth.w.empty() || increments.any)) {
        if (increments.any) {  // the first sample's increment lies before the running integrals' start
          increments.th += dth;
          increments.v += dv;
        }
        increments.any = true;
        truth.w.add_integrated(t, increments.th);
        truth.f.add_integrated(t, increments.v);
      } else {
        truth.w.add(t, vec3(j.value("w", nlohmann::json())));
        truth.f.add(t, vec3(j.value("f", nlohmann::json())));
      }
      if (std::isfinite(t)) {
        if (!std::isfinite(truth.t_first)) truth.t_first = t;
        truth.t_last = t;
      }
      if (const auto it = j.find("standing"); it != j.end() && it->is_boolean() && std::isfinite(t)) {
        truth.has_standing = true;
        const bool standing = it->get<bool>();
        truth.vehicle.set(t, standing ? eval::Motion::standing : eval::Motion::moving);
        if (!standing && !truth.first_moving) truth.first_moving = t;
      }
      if (j.contains("nw") && j.contains("nf")) {
        truth.has_noise = true;
        truth.nw.add_integrated(t, vec3(j["nw"]));
        truth.nf.add_integrated(t, vec3(j["nf"]));
      }
      if (j.contains("nb")) {
        truth.has_drift = true;
        truth.nb.add_integrated(t, vec3(j["nb"]));
      }
    } else if (type == "header") {
      // Noise densities as the simulator's header states them (SI units).
      if (auto v = find_number(j, {"noise", "gyro_noise_density"})) truth.gyro_noise = v;
      if (auto v = find_number(j, {"noise", "acc_noise_density"})) truth.acc_noise = v;
    }
  }, err);
}

nlohmann::json growth_json(const eval::ErrorGrowth& g, int axis) {
  return {{"eps_deg", g.eps[axis] / deg_to_rad}, {"dv_m_s", g.dv[axis]}, {"ds_km", g.ds[axis] / 1000.0}};
}

nlohmann::json vec_json3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

/// The published variances against the squared errors (absent when no output had them).
void add_variance_json(nlohmann::json& j, const char* key, const eval::VarianceCheck& c) {
  if (c.outputs == 0) return;
  const auto ratio = [](const Eigen::Vector3d& r) {
    nlohmann::json a = nlohmann::json::array();
    for (int k = 0; k < 3; ++k) a.push_back(std::isfinite(r[k]) ? nlohmann::json(r[k]) : nlohmann::json());
    return a;
  };
  j[key] = {{"outputs", c.outputs},
            {"dth_var", vec_json3(c.dth_var)}, {"dth_mse", vec_json3(c.dth_mse)}, {"dth_ratio", ratio(c.dth_ratio())},
            {"dv_var", vec_json3(c.dv_var)},   {"dv_mse", vec_json3(c.dv_mse)},   {"dv_ratio", ratio(c.dv_ratio())}};
}

nlohmann::json spread_json(const eval::BlockSpread& b) {
  auto dph = [](const Eigen::Vector3d& v) { return vec_json3(v / deg_to_rad * 3600.0); };
  auto mg = [](const Eigen::Vector3d& v) { return vec_json3(v * m_s2_to_mg); };
  return {{"blocks", b.blocks},
          {"gyro_mean_dph", dph(b.gyro_mean)}, {"gyro_std_dph", dph(b.gyro_std)},
          {"acc_mean_mg", mg(b.acc_mean)},     {"acc_std_mg", mg(b.acc_std)}};
}

nlohmann::json score_json(const eval::StandstillScore& s) {
  return {{"span_s", s.span_s},
          {"truth_standing_s", s.truth_standing_s},
          {"truth_moving_s", s.truth_moving_s},
          {"missed_standstill_s", s.missed_s},
          {"missed_standstill_n", s.missed_n},
          {"false_standstill_s", s.false_s},
          {"false_standstill_n", s.false_n},
          {"undecided_s", s.unknown_s}};
}

/// Loads the run, the baseline and the truth, scores them and prints the table.
int run_eval(const EvalOptions& o) {
  if (o.nav) {
    NavEvalOptions n;
    n.jsonl = o.jsonl;
    n.truth = o.truth;
    n.window = o.window;
    n.from = o.from;
    n.after_motion = o.after_motion;
    n.json = o.json;
    n.floor_draws = o.floor_draws;
    n.gyro_noise = o.gyro_noise;
    n.acc_noise = o.acc_noise;
    n.aided = o.aided;
    n.aided_for = o.aided_for;
    return run_eval_nav(n);
  }
  std::string err;
  std::vector<eval::RunOutput> run, base;
  eval::RunEvents events, base_events;
  if (!load_run(o.jsonl, run, err, &events)) {
    std::fprintf(stderr, "rimuctl eval: %s\n", err.c_str());
    return EX_NOINPUT;
  }
  if (run.empty()) {
    std::fprintf(stderr, "rimuctl eval: %s has no imu messages\n", o.jsonl.c_str());
    return EXIT_FAILURE;
  }
  if (!o.baseline.empty()) {
    if (!load_run(o.baseline, base, err, &base_events)) {
      std::fprintf(stderr, "rimuctl eval: %s\n", err.c_str());
      return EX_NOINPUT;
    }
    if (base.empty()) {
      std::fprintf(stderr, "rimuctl eval: baseline %s has no imu messages\n", o.baseline.c_str());
      return EXIT_FAILURE;
    }
  }
  eval::Truth truth;
  if (!o.truth.empty()) {
    if (!load_truth(o.truth, truth, err)) {
      std::fprintf(stderr, "rimuctl eval: %s\n", err.c_str());
      return EX_NOINPUT;
    }
    if (truth.w.empty()) {
      std::fprintf(stderr, "rimuctl eval: %s has no sample records\n", o.truth.c_str());
      return EXIT_FAILURE;
    }
  }
  const double ng = o.gyro_noise.value_or(truth.gyro_noise.value_or(mti1_gyro_noise));
  const double na = o.acc_noise.value_or(truth.acc_noise.value_or(mti1_acc_noise));
  const eval::NoiseFloor floor = eval::noise_floor(ng, na, o.at);

  eval::TruthSource src;
  if (!o.is_static) src.truth = &truth;
  src.static_f = eval::alignment_f(run);
  std::optional<double> abs_start;  // an absolute window start (device time)
  if (o.after_motion) {
    if (!truth.has_standing) {
      std::fprintf(stderr, "rimuctl eval: --after-motion: %s has no \"standing\" in its samples\n", o.truth.c_str());
      return EXIT_FAILURE;
    }
    if (!truth.first_moving) {
      std::fprintf(stderr, "rimuctl eval: --after-motion: the vehicle never moves in %s\n", o.truth.c_str());
      return EXIT_FAILURE;
    }
    abs_start = *truth.first_moving + *o.after_motion;
  }
  const double start = abs_start.value_or(eval::window_start(run, o.from));
  const eval::RunResult res = eval::evaluate(run, src, start, o.at, o.is_static ? nullptr : &truth, &events);
  if (res.outputs == 0) {
    std::fprintf(stderr, "rimuctl eval: no output starts at or after t=%.3f\n", start);
    return EXIT_FAILURE;
  }
  std::optional<eval::RunResult> bres;
  if (!base.empty()) {
    eval::TruthSource bsrc = src;
    bsrc.static_f = eval::alignment_f(base);
    bres = eval::evaluate(base, bsrc, abs_start.value_or(eval::window_start(base, o.from)), o.at,
                    o.is_static ? nullptr : &truth, &base_events);
  }
  const double covered = res.b - res.a;
  if (covered < o.at * 0.99) {
    std::fprintf(stderr, "rimuctl eval: warning: the run covers only %.1f s of the %.1f s window; "
                         "the table extrapolates its mean errors to T\n", covered, o.at);
  }
  const double gaps = covered - res.covered;
  if (gaps > 1e-6 * std::max(1.0, covered)) {
    std::fprintf(stderr, "rimuctl eval: warning: the outputs leave %.3f s of the window uncovered; "
                         "the means are over the %.3f s they cover\n", gaps, res.covered);
  }

  // The vehicle-dynamics detector against the truth's standing flag: over the run (the
  // span both cover) and over the window.
  std::optional<eval::StandstillScore> det_run, det_win;
  if (truth.has_standing && events.has_vehicle) {
    const double r0 = std::max(run.front().t - run.front().dt, truth.t_first);
    const double r1 = std::min(run.back().t, truth.t_last);
    det_run = eval::score_standstill(truth.vehicle, events.vehicle, r0, r1);
    det_win = eval::score_standstill(truth.vehicle, events.vehicle, res.a, res.b);
  }
  std::optional<double> truth_moving_in_window;
  if (truth.has_standing)
    truth_moving_in_window = eval::score_standstill(truth.vehicle, truth.vehicle, res.a, res.b).truth_moving_s;

  // Errors that follow the motion: their spread over short blocks (Eq. (3) sees only means).
  std::optional<eval::BlockErrors> blocks;
  if (!o.is_static && !truth.w.empty()) blocks = eval::block_errors(run, truth, res.a, res.b, o.block);

  const char* names[3] = {"x", "y", "z"};
  if (o.json) {
    nlohmann::json j = {{"T", o.at}, {"from", res.a}, {"to", res.b}, {"outputs", res.outputs},
                        {"covered_s", res.covered},
                        {"floor", {{"eps_deg", floor.eps / deg_to_rad}, {"dv_m_s", floor.dv}, {"ds_km", floor.ds / 1000.0}}},
                        {"acc_inplane_mg", eval::acc_inplane_mg(res)},
                        {"acc_inplane_worst_mg", eval::acc_inplane_worst_mg(res)}};
    if (truth.first_moving) j["vehicle_first_moving"] = *truth.first_moving;
    if (truth_moving_in_window) j["window_truth_moving_s"] = *truth_moving_in_window;
    if (res.z_ref) j["z_drift_ref"] = {res.z_ref->t0, res.z_ref->t1};
    if (!events.refreshes.empty()) j["axial_bias_updates"] = events.refreshes.size();
    if (det_run) j["detector"] = {{"run", score_json(*det_run)}, {"window", score_json(*det_win)}};
    if (blocks)
      j["blocks"] = {{"s", blocks->block_s},
                     {"noise_removed", blocks->noise_removed},
                     {"drift_removed", blocks->drift_removed},
                     {"moving", spread_json(blocks->moving)},
                     {"standing", spread_json(blocks->standing)}};
    // Mean published variance vs mean squared increment error: the window's compensated
    // outputs, and the run's pass-through (rm:false) ones.
    add_variance_json(j, "variance", eval::check_variances(run, src, res.a, res.b, eval::VarianceSelection::compensated));
    add_variance_json(j, "variance_passthrough",
                      eval::check_variances(run, src, -INFINITY, INFINITY, eval::VarianceSelection::passthrough));
    for (int k = 0; k < 3; ++k) {
      nlohmann::json ax = growth_json(res.at_T, k);
      ax["eps_over_floor"] = std::abs(res.at_T.eps[k]) / floor.eps;
      ax["dv_over_floor"] = std::abs(res.at_T.dv[k]) / floor.dv;
      ax["acc_err_mg"] = res.da[k] * m_s2_to_mg;
      if (res.noise) {
        ax["eps_noise_deg"] = res.noise->eps[k] / deg_to_rad;
        ax["eps_excess_deg"] = (res.at_T.eps[k] - res.noise->eps[k]) / deg_to_rad;
        ax["eps_excess_over_floor"] = std::abs(res.at_T.eps[k] - res.noise->eps[k]) / floor.eps;
        ax["dv_noise_m_s"] = res.noise->dv[k];
      }
      if (res.drift_eps) {
        // The axial gyro's bias drift is not modulated: no RM can remove what it does
        // after the start-up calibration. Reported so a Z figure can be read against it.
        ax["eps_drift_deg"] = (*res.drift_eps)[k] / deg_to_rad;
        if (res.noise)
          ax["eps_beyond_noise_and_drift_deg"] = (res.at_T.eps[k] - res.noise->eps[k] - (*res.drift_eps)[k]) / deg_to_rad;
      }
      if (bres && bres->outputs > 0) {
        ax["baseline"] = growth_json(bres->at_T, k);
        ax["eps_ratio"] = std::abs(res.at_T.eps[k]) / std::max(1e-300, std::abs(bres->at_T.eps[k]));
        ax["dv_ratio"] = std::abs(res.at_T.dv[k]) / std::max(1e-300, std::abs(bres->at_T.dv[k]));
        ax["ds_ratio"] = std::abs(res.at_T.ds[k]) / std::max(1e-300, std::abs(bres->at_T.ds[k]));
      }
      j["axes"][names[k]] = std::move(ax);
    }
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("window %.1f s from t=%.4f (%zu outputs), Eq. (3) at T=%.0f s\n", covered, res.a,
                res.outputs, o.at);
    if (truth.first_moving)
      std::printf("vehicle first moves at t=%.4f; it moves %.1f s of the window\n", *truth.first_moving,
                  truth_moving_in_window.value_or(0.0));
    std::printf("axis  eps[deg]     dV[m/s]      dS[km]   acc err[mg]  eps/floor");
    if (res.noise) std::printf("  noise eps[deg]  excess[deg]  excess/floor");
    if (bres) std::printf("  eps ratio  dV ratio");
    std::printf("\n");
    for (int k = 0; k < 3; ++k) {
      std::printf("%-4s %9.4f %11.3f %11.4f %11.4f %10.2f", names[k], res.at_T.eps[k] / deg_to_rad,
                  res.at_T.dv[k], res.at_T.ds[k] / 1000.0, res.da[k] * m_s2_to_mg,
                  std::abs(res.at_T.eps[k]) / floor.eps);
      if (res.noise)
        std::printf("  %14.4f  %11.4f  %12.2f", res.noise->eps[k] / deg_to_rad, (res.at_T.eps[k] - res.noise->eps[k]) / deg_to_rad,
                    std::abs(res.at_T.eps[k] - res.noise->eps[k]) / floor.eps);
      if (bres)
        std::printf("  %9.4f  %8.4f", std::abs(res.at_T.eps[k]) / std::abs(bres->at_T.eps[k]),
                    std::abs(res.at_T.dv[k]) / std::abs(bres->at_T.dv[k]));
      std::printf("\n");
    }
    std::printf("in-plane acc error: %.4f mg (rms of X, Y), worst axis %.4f mg\n", eval::acc_inplane_mg(res),
                eval::acc_inplane_worst_mg(res));
    std::printf("white-noise floor: eps %.4f deg, dV %.3f m/s, dS %.4f km\n", floor.eps / deg_to_rad,
                floor.dv, floor.ds / 1000.0);
    if (blocks) {
      std::printf("errors over %.1f s blocks, spread (std) beyond the%s%s: gyro x y z [deg/h], acc x y z [mg]\n",
                  blocks->block_s, blocks->noise_removed ? " realised white noise" : " (white noise kept)",
                  blocks->drift_removed ? " and gyro bias instability" : "");
      for (const auto& [label, b] : {std::pair{"moving", blocks->moving}, std::pair{"standing", blocks->standing}}) {
        if (b.blocks == 0) continue;
        const Eigen::Vector3d g = b.gyro_std / deg_to_rad * 3600.0, a = b.acc_std * m_s2_to_mg;
        std::printf("%-9s %4zu blocks  %8.2f %8.2f %8.2f   %7.4f %7.4f %7.4f\n", label, b.blocks, g.x(), g.y(),
                    g.z(), a.x(), a.y(), a.z());
      }
      if (blocks->moving.blocks + blocks->standing.blocks == 0)
        std::printf("no block: %s\n", truth.has_standing ? "the window holds no contiguous compensated outputs that long"
                                                          : "the truth has no \"standing\" in its samples");
    }
    if (det_run) {
      std::printf("standstill detector    truth standing[s]  truth moving[s]  missed standstill[s] (n)  "
                  "false standstill[s] (n)  undecided[s]\n");
      for (const auto& [label, sc] : {std::pair{"run", *det_run}, std::pair{"window", *det_win}})
        std::printf("%-21s %18.1f %16.1f %15.2f (%d) %18.2f (%d) %13.1f\n", label, sc.truth_standing_s,
                    sc.truth_moving_s, sc.missed_s, sc.missed_n, sc.false_s, sc.false_n, sc.unknown_s);
    } else if (truth.has_standing) {
      std::printf("standstill detector: the run has no vehicle_moving / vehicle_standing events\n");
    }
  }

  if (!o.plot.empty()) {
    PlotSeries run_series{o.jsonl, res.curve};
    std::optional<PlotSeries> base_series;
    if (bres) base_series = PlotSeries{o.baseline, bres->curve};
    if (!write_eval_plot(o.plot, run_series, base_series, floor, err)) {
      std::fprintf(stderr, "rimuctl eval: plot failed: %s\n", err.c_str());
      return EXIT_FAILURE;
    }
  }
  return EX_OK;
}

/// The rule between options that CLI11's excludes/needs cannot say: a truth is needed.
void check_truth_given(const EvalOptions& o) {
  if (o.truth.empty() && !o.is_static) throw CLI::RequiredError("--truth FILE or --static");
}

void add_nav(CLI::App& sub, EvalOptions& o) {
  auto* nav = sub.add_flag("--nav", o.nav,
                           "the navigation yardstick instead of Eq. (3): free-inertial strapdown from the\n"
                           "truth's state at each window's start; horizontal position, velocity and heading\n"
                           "error after 60 s and 120 s, pooled over windows, beside the same on the truth's\n"
                           "own increments and on the white-noise floor (needs --truth with pos/vel/att)");
  nav->needs(sub.get_option("--truth"));
  for (const char* other : {"--static", "--baseline", "--plot", "--at", "--block"}) nav->excludes(sub.get_option(other));
  constexpr cli::NumberRange at_least_1s{1.0, std::numeric_limits<double>::infinity(), false, "a number >= 1"};
  cli::add_number(sub, "--window", o.window, at_least_1s,
                  "with --nav: a window starts every S seconds (default 30), from the truth's first\n"
                  "moving sample (or --from / --after-motion)")
      ->type_name("S")
      ->needs(nav);
  sub.add_option("--floor-draws", o.floor_draws, "with --nav: white-noise draws pooled for the floor (default 3)")
      ->type_name("N")
      ->check(CLI::Range(1, 100))
      ->needs(nav);
  auto* aided = sub.add_flag("--aided", o.aided,
                             "with --nav: through a GNSS/INS filter instead (21-state EKF, GNSS positions every\n"
                             "second from the truth, 2 cm): outages every --window s from --aided-for s after\n"
                             "the first window's place, each scored after 60 s and 120 s")
                    ->needs(nav);
  cli::add_number(sub, "--aided-for", o.aided_for, cli::non_negative,
                  "with --aided: seconds of aided driving before the first outage (default 120)")
      ->type_name("S")
      ->needs(aided);
}

void add_inputs(CLI::App& sub, EvalOptions& o) {
  sub.add_option("--jsonl", o.jsonl, "the run: the imu lines of rimud --replay (or rimuctl watch --json)")
      ->type_name("FILE")
      ->required()
      ->check(cli::non_empty());
  auto* truth = sub.add_option("--truth", o.truth, "the truth to score against: rimu-sim --truth")
                    ->type_name("FILE")
                    ->check(cli::non_empty());
  sub.add_flag("--static", o.is_static, "score against a body at rest instead: w = 0, f = the mean output of\n"
                                         "the first 10 s")
      ->excludes(truth);
  sub.add_option("--baseline", o.baseline, "another run: the table adds the ratios to it")->type_name("FILE");
}

void add_window(CLI::App& sub, EvalOptions& o) {
  cli::add_number(sub, "--at", o.at, cli::positive, "Eq. (3) at T seconds (default 300)")->type_name("T");
  auto* from = cli::add_number(sub, "--from", o.from, cli::non_negative,
                               "the window starts S s after the run's first output interval starts\n"
                               "(default: 20 s after the first compensated output)")
                   ->type_name("S");
  cli::add_number(sub, "--after-motion", o.after_motion, cli::non_negative,
                  "the window starts S s after the truth's first sample where the vehicle\n"
                  "does not stand (needs --truth with \"standing\")")
      ->type_name("S")
      ->excludes(from)
      ->needs(sub.get_option("--truth"));
}

void add_blocks(CLI::App& sub, EvalOptions& o) {
  constexpr cli::NumberRange block_range{0.01, 1e6, false, "a number >= 0.01"};
  cli::add_number(sub, "--block", o.block, block_range,
                  "the errors that follow the motion: their spread over blocks of S seconds of\n"
                  "contiguous outputs, moving and standing apart, beyond the truth's realised white\n"
                  "noise and gyro bias instability (default 2)")
      ->type_name("S");
}

void add_outputs(CLI::App& sub, EvalOptions& o) {
  sub.add_option("--plot", o.plot, "a PNG of the error growth (needs python3-matplotlib)")->type_name("OUT.png");
  sub.add_flag("--json", o.json, "the table as one JSON object");
  cli::add_number(sub, "--gyro-noise", o.gyro_noise, cli::non_negative,
                  "gyro white-noise density of the floor (default: the truth's header, else\n"
                  "the MTi-1's 0.007 deg/s/sqrt(Hz))")
      ->type_name("RAD_S_RTHZ");
  cli::add_number(sub, "--acc-noise", o.acc_noise, cli::non_negative,
                  "accelerometer white-noise density of the floor (default: the truth's\n"
                  "header, else the MTi-1's 120 ug/sqrt(Hz))")
      ->type_name("M_S2_RTHZ");
}

}  // namespace

Command add_eval(CLI::App& app) {
  auto* sub = app.add_subcommand("eval", "the Eq. (3) error table of a run");
  sub->footer("Per axis the angle, velocity and position errors after T s (eps, dV, dS), with the\n"
              "white-noise floor and, with --baseline, the ratio to the baseline run; with --nav the\n"
              "navigation yardstick. Exit 66 when an input cannot be read, 1 when it holds nothing to\n"
              "score.");
  auto o = std::make_shared<EvalOptions>();
  add_inputs(*sub, *o);
  add_window(*sub, *o);
  add_outputs(*sub, *o);
  add_blocks(*sub, *o);
  add_nav(*sub, *o);
  sub->callback([o] { check_truth_given(*o); });
  return {sub, [o] { return run_eval(*o); }};
}

}  // namespace rimu::ctl
