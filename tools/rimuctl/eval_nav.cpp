#include "tools/rimuctl/eval_nav.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/eval/nav_evaluation.hpp"
#include "core/units.hpp"
#include "daemon/exit_status.hpp"
#include "tools/rimuctl/jsonl.hpp"

namespace rimu::ctl {
namespace {

constexpr double horizons[] = {60.0, 120.0};
constexpr std::size_t n_horizons = 2;

bool vec3(const nlohmann::json& j, const char* key, Eigen::Vector3d& out) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 3) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number()) return false;
    out[static_cast<Eigen::Index>(i)] = (*it)[i].get<double>();
  }
  return out.allFinite();
}

/// A per-axis density from the header's config (one number or three).
std::optional<Eigen::Vector3d> density(const nlohmann::json& cfg, const char* triad, const char* key, double scale) {
  const auto s = cfg.find("sensor");
  if (s == cfg.end() || !s->contains(triad) || !(*s)[triad].contains(key)) return std::nullopt;
  const nlohmann::json& v = (*s)[triad][key];
  if (v.is_number()) return Eigen::Vector3d::Constant(v.get<double>() * scale);
  if (v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number())
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()) * scale;
  return std::nullopt;
}

struct LoadedTruth {
  eval::NavTruth nav;
  bool has_header_nav = false;
  std::size_t samples_without_state = 0;
  std::optional<Eigen::Vector3d> gyro_noise, acc_noise;
  std::uint64_t seed = 0;  ///< the simulation's seed (the floor's draws differ from run to run)
};

bool load_truth(const std::string& path, LoadedTruth& out, std::string& err) {
  return for_each_json_line(path, [&](const nlohmann::json& j) {
    const std::string type = j.value("type", "");
    if (type == "header") {
      if (const auto it = j.find("nav"); it != j.end() && it->is_object()) {
        out.has_header_nav = true;
        out.nav.earth.omega = it->value("earth_rate_rad_s", earth_rate);
        out.nav.earth.gravity_offset = it->value("gravity_offset_m_s2", 0.0);
      }
      if (const auto sd = j.find("seed"); sd != j.end() && sd->is_number_unsigned()) out.seed = sd->get<std::uint64_t>();
      if (const auto c = j.find("config"); c != j.end() && c->is_object()) {
        out.gyro_noise = density(*c, "gyro", "noise_density_dps_rthz", deg_to_rad);
        out.acc_noise = density(*c, "acc", "noise_density_ug_rthz", micro_g);
      }
      return;
    }
    if (type != "sample") return;
    const auto t = j.find("t");
    if (t == j.end() || !t->is_number()) return;
    Eigen::Vector3d w, f, pos, vel;
    Eigen::Vector4d q;
    const auto att = j.find("att");
    bool ok = vec3(j, "w", w) && vec3(j, "f", f) && vec3(j, "pos", pos) && vec3(j, "vel", vel) && att != j.end() &&
              att->is_array() && att->size() == 4;
    if (ok) {
      for (std::size_t i = 0; i < 4; ++i) {
        if (!(*att)[i].is_number()) ok = false;
        else q[static_cast<Eigen::Index>(i)] = (*att)[i].get<double>();
      }
    }
    if (!ok) {
      ++out.samples_without_state;
      return;
    }
    const double time = t->get<double>();
    if (!out.nav.t.empty() && !(time > out.nav.t.back())) return;  // time must increase
    eval::NavState s;
    s.pos = Eigen::Vector3d(pos.x() * deg_to_rad, pos.y() * deg_to_rad, pos.z());
    s.vel = vel;
    s.att = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    out.nav.t.push_back(time);
    out.nav.state.push_back(s);
    out.nav.w.push_back(w);
    out.nav.f.push_back(f);
    Eigen::Vector3d dth, dv, nb;
    if (vec3(j, "dth", dth) && vec3(j, "dv", dv)) {
      out.nav.dth.push_back(dth);
      out.nav.dv.push_back(dv);
    }
    if (vec3(j, "nb", nb)) out.nav.gyro_instability.push_back(nb);
    if (const auto st = j.find("standing"); st != j.end() && st->is_boolean() && !st->get<bool>() &&
                                            !out.nav.first_moving)
      out.nav.first_moving = time;
  }, err);
}

struct LoadedRun {
  std::vector<eval::NavIncrement> inc;
  std::string mode;
  std::size_t passthrough = 0;
};

bool load_run(const std::string& path, LoadedRun& out, std::string& err) {
  return for_each_json_line(path, [&](const nlohmann::json& j) {
    if (j.value("type", "") != "imu") return;
    eval::NavIncrement k;
    const auto t = j.find("t"), dt = j.find("dt");
    if (t == j.end() || dt == j.end() || !t->is_number() || !dt->is_number()) return;
    if (!vec3(j, "dth", k.dth) || !vec3(j, "dv", k.dv)) return;
    k.t = t->get<double>();
    k.dt = dt->get<double>();
    if (!std::isfinite(k.t) || !std::isfinite(k.dt)) return;
    if (!out.inc.empty() && !(k.t > out.inc.back().t)) return;
    if (out.mode.empty()) out.mode = j.value("mode", "");
    if (!j.value("rm", true)) ++out.passthrough;
    out.inc.push_back(k);
  }, err);
}

nlohmann::json stat_json(const eval::NavStat& s, double scale) {
  if (s.n == 0) return nullptr;
  return {{"n", s.n}, {"mean", s.mean * scale}, {"rms", s.rms * scale}, {"max", s.max * scale}};
}

nlohmann::json row_json(const eval::NavSummary& s) {
  nlohmann::json r = nlohmann::json::object();
  for (std::size_t h = 0; h < n_horizons; ++h) {
    r[std::to_string(static_cast<int>(horizons[h]))] = {{"windows", s.pos_h[h].n},
                                                        {"pos_h_m", stat_json(s.pos_h[h], 1.0)},
                                                        {"vel_h_m_s", stat_json(s.vel_h[h], 1.0)},
                                                        {"heading_deg", stat_json(s.heading[h], rad_to_deg)}};
  }
  return r;
}

struct Row {
  const char* key;
  std::string label;
  eval::NavSummary summary;
};

}  // namespace

int run_eval_nav(const NavEvalOptions& o) {
  std::string err;
  LoadedTruth truth;
  if (!load_truth(o.truth, truth, err)) {
    std::fprintf(stderr, "rimuctl eval --nav: %s\n", err.c_str());
    return EX_NOINPUT;
  }
  if (truth.nav.t.size() < 2) {
    std::fprintf(stderr,
                 "rimuctl eval --nav: %s has no samples with \"pos\", \"vel\" and \"att\" (a truth from an older "
                 "rimu-sim? write it again with this one)\n",
                 o.truth.c_str());
    return EXIT_FAILURE;
  }
  if (!truth.has_header_nav)
    std::fprintf(stderr, "rimuctl eval --nav: warning: %s states no \"nav\" in its header; taking the WGS-84 "
                         "Earth rate and plain normal gravity\n", o.truth.c_str());
  LoadedRun run;
  if (!load_run(o.jsonl, run, err)) {
    std::fprintf(stderr, "rimuctl eval --nav: %s\n", err.c_str());
    return EX_NOINPUT;
  }
  if (run.inc.empty()) {
    std::fprintf(stderr, "rimuctl eval --nav: %s has no imu messages\n", o.jsonl.c_str());
    return EXIT_FAILURE;
  }
  const eval::NavTruth& tr = truth.nav;
  // Where the windows start: after the vehicle first moves (or --from / --after-motion).
  double first = 0.0;
  if (o.from) {
    first = run.inc.front().t - run.inc.front().dt + *o.from;
  } else if (tr.first_moving) {
    first = *tr.first_moving + o.after_motion.value_or(0.0);
  } else if (o.after_motion) {
    std::fprintf(stderr, "rimuctl eval --nav: --after-motion: the vehicle never moves in %s\n", o.truth.c_str());
    return EXIT_FAILURE;
  } else {
    first = std::max(tr.t.front(), run.inc.front().t - run.inc.front().dt);
  }
  first = std::max(first, tr.t.front());
  const double last = std::min(tr.t.back(), run.inc.back().t);
  // Free-inertial: windows from `first`; aided: the filter starts at `first`, outages later.
  const double first_window = o.aided ? first + o.aided_for : first;
  std::vector<double> starts = eval::nav_window_starts(tr, first_window, o.window, horizons[1], last);
  if (starts.empty()) starts = eval::nav_window_starts(tr, first_window, o.window, horizons[0], last);
  if (starts.empty()) {
    if (o.aided)
      std::fprintf(stderr, "rimuctl eval --nav --aided: the run and the truth cover %.1f s from t=%.3f: shorter than "
                           "%.0f s aided and a %.0f s outage\n",
                   std::max(0.0, last - first), first, o.aided_for, horizons[0]);
    else
      std::fprintf(stderr, "rimuctl eval --nav: the run and the truth cover %.1f s from t=%.3f: shorter than %.0f s\n",
                   std::max(0.0, last - first), first, horizons[0]);
    return EXIT_FAILURE;
  }
  const std::vector<double> hz(std::begin(horizons), std::end(horizons));
  const Eigen::Vector3d ng = o.gyro_noise ? Eigen::Vector3d::Constant(*o.gyro_noise)
                                          : truth.gyro_noise.value_or(Eigen::Vector3d::Constant(0.007 * deg_to_rad));
  const Eigen::Vector3d na = o.acc_noise ? Eigen::Vector3d::Constant(*o.acc_noise)
                                         : truth.acc_noise.value_or(Eigen::Vector3d::Constant(120.0 * micro_g));

  // The aided filter's sensor model: the floor's white noise; the same GNSS fixes for every row.
  eval::AidingOptions aiding;
  aiding.tuning.gyro_noise = ng;
  aiding.tuning.acc_noise = na;
  aiding.seed = truth.seed * 1000u + 7u;
  auto windows = [&](const std::vector<eval::NavIncrement>& inc) {
    return o.aided ? eval::evaluate_outages(inc, tr, first, starts, hz, aiding) : eval::evaluate_nav(inc, tr, starts, hz);
  };
  const std::vector<eval::NavIncrement> truth_inc = eval::truth_increments(tr);
  const bool has_instability = tr.gyro_instability.size() == tr.t.size();
  std::vector<eval::NavWindow> floor_windows, axial_windows;
  for (int d = 0; d < o.floor_draws; ++d) {
    // Fixed seeds, different for every simulation seed: the draws of one truth are always the same.
    const std::uint64_t seed = truth.seed * 1000u + 17u + static_cast<std::uint64_t>(d);
    const std::vector<eval::NavIncrement> noisy = eval::add_white_noise(truth_inc, ng, na, seed);
    const auto w = windows(noisy);
    floor_windows.insert(floor_windows.end(), w.begin(), w.end());
    if (!has_instability) continue;
    const auto a = windows(eval::add_axial_instability(noisy, tr));
    axial_windows.insert(axial_windows.end(), a.begin(), a.end());
  }
  std::vector<Row> rows = {
      {"run", "run (" + (run.mode.empty() ? std::string("?") : run.mode) + ")",
       eval::summarise_nav(windows(run.inc), n_horizons)},
      {"truth", "truth increments", eval::summarise_nav(windows(truth_inc), n_horizons)},
      {"truth_run_intervals", "truth over the run's intervals",
       eval::summarise_nav(windows(eval::truth_increments_over(tr, run.inc)), n_horizons)},
      {"floor", "white-noise floor (" + std::to_string(o.floor_draws) + " draws)",
       eval::summarise_nav(floor_windows, n_horizons)},
  };
  // The floor of a single-axis rotation: the white noise and the gyro's bias instability on
  // the axis, which the rotation does not modulate (when the truth states it: rimu-sim's "nb").
  if (has_instability)
    rows.push_back({"floor_axial", "floor + axial bias instability", eval::summarise_nav(axial_windows, n_horizons)});

  if (o.json) {
    nlohmann::json j = {{"nav", true},
                        {"window_s", o.window},
                        {"first_window", starts.front()},
                        {"window_starts", starts},
                        {"horizons_s", hz},
                        {"run_mode", run.mode},
                        {"run_outputs", run.inc.size()},
                        {"run_passthrough", run.passthrough},
                        {"floor_draws", o.floor_draws},
                        {"gyro_noise_rad_s_rthz", {ng.x(), ng.y(), ng.z()}},
                        {"acc_noise_m_s2_rthz", {na.x(), na.y(), na.z()}}};
    if (tr.first_moving) j["vehicle_first_moving"] = *tr.first_moving;
    if (o.aided) {
      const eval::GnssInsTuning& k = aiding.tuning;
      j["aided"] = {{"filter_start", first},
                    {"aided_for_s", o.aided_for},
                    {"gnss_period_s", aiding.gnss_period_s},
                    {"gnss_sigma_m", {k.gnss_horizontal, k.gnss_vertical}},
                    {"gyro_bias_sigma_dps", k.gyro_bias_initial * rad_to_deg},
                    {"gyro_bias_instability_dph", k.gyro_bias_instability * rad_s_to_deg_h},
                    {"acc_bias_sigma_mg", k.acc_bias_initial * m_s2_to_mg},
                    {"acc_bias_instability_mg", k.acc_bias_instability * m_s2_to_mg},
                    {"scale_sigma_ppm", k.scale_initial * 1e6},
                    {"scale_instability_ppm", k.scale_instability * 1e6},
                    {"corr_time_s", k.corr_time_s}};
    }
    for (const Row& r : rows) j["rows"][r.key] = row_json(r.summary);
    // The run against the floor: the ratio of the RMS over windows.
    const eval::NavSummary& run_s = rows[0].summary;
    auto ratios = [&](const char* key, const eval::NavSummary& floor_s) {
      for (std::size_t h = 0; h < n_horizons; ++h) {
        if (run_s.pos_h[h].n == 0 || floor_s.pos_h[h].n == 0) continue;
        j[key][std::to_string(static_cast<int>(horizons[h]))] = {
            {"pos_h", run_s.pos_h[h].rms / floor_s.pos_h[h].rms},
            {"vel_h", run_s.vel_h[h].rms / floor_s.vel_h[h].rms},
            {"heading", run_s.heading[h].rms / floor_s.heading[h].rms}};
      }
    };
    ratios("run_over_floor", rows[3].summary);
    if (has_instability) ratios("run_over_floor_axial", rows[4].summary);
    std::printf("%s\n", j.dump().c_str());
    return EX_OK;
  }
  if (o.aided)
    std::printf("aided navigation yardstick: a GNSS/INS filter (21 states) from the truth's state at t=%.3f, GNSS\n"
                "positions every %g s (σ %g m, %g m up), %zu outage%s every %g s from t=%.3f, free-inertial on the\n"
                "sensor errors it estimated; run: %zu imu outputs (%zu pass-through)\n",
                first, aiding.gnss_period_s, aiding.tuning.gnss_horizontal, aiding.tuning.gnss_vertical, starts.size(),
                starts.size() == 1 ? "" : "s", o.window, starts.front(), run.inc.size(), run.passthrough);
  else
    std::printf("navigation yardstick: free-inertial strapdown (WGS-84, Earth and transport rate, normal gravity)\n"
                "from the truth's state, %zu window%s every %g s from t=%.3f; run: %zu imu outputs (%zu pass-through)\n",
                starts.size(), starts.size() == 1 ? "" : "s", o.window, starts.front(), run.inc.size(), run.passthrough);
  for (std::size_t h = 0; h < n_horizons; ++h) {
    std::printf("\nafter %.0f s              windows  horizontal position [m]      horizontal velocity [m/s]  "
                "heading [deg]\n", horizons[h]);
    std::printf("%-32s     mean      rms      max     mean     rms     max     mean     rms     max\n", "");
    for (const Row& r : rows) {
      const eval::NavSummary& s = r.summary;
      if (s.pos_h[h].n == 0) {
        std::printf("%-32s %3zu  (no window reaches %.0f s)\n", r.label.c_str(), std::size_t{0}, horizons[h]);
        continue;
      }
      std::printf("%-32s %3zu %8.3f %8.3f %8.3f %8.4f %7.4f %7.4f %8.4f %7.4f %7.4f\n", r.label.c_str(), s.pos_h[h].n,
                  s.pos_h[h].mean, s.pos_h[h].rms, s.pos_h[h].max, s.vel_h[h].mean, s.vel_h[h].rms, s.vel_h[h].max,
                  s.heading[h].mean * rad_to_deg, s.heading[h].rms * rad_to_deg, s.heading[h].max * rad_to_deg);
    }
  }
  return EX_OK;
}

}  // namespace rimu::ctl
