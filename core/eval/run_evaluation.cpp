#include "core/eval/run_evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace rimu::eval {

Eigen::Vector3d TruthSource::w(double a, double b) const {
  return truth ? truth->w.integral(a, b) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d TruthSource::f(double a, double b) const {
  return truth ? truth->f.integral(a, b) : Eigen::Vector3d(static_f * (b - a));
}

Eigen::Vector3d alignment_f(const std::vector<RunOutput>& run, double seconds) {
  if (run.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_dv = Eigen::Vector3d::Zero();
  double sum_dt = 0;
  const double start = run.front().t - run.front().dt;
  for (const RunOutput& r : run) {
    if (r.t > start + seconds) break;
    sum_dv += r.dv;
    sum_dt += r.dt;
  }
  return sum_dt > 0 ? Eigen::Vector3d(sum_dv / sum_dt) : Eigen::Vector3d::Zero();
}

double window_start(const std::vector<RunOutput>& run, const std::optional<double>& from) {
  const double stream_start = run.front().t - run.front().dt;
  if (from) return stream_start + *from;
  for (const RunOutput& r : run)
    if (r.rm) return r.t - r.dt + 20.0;
  return stream_start;
}

namespace {

// The drift since the start-up calibration: the window's mean bias instability minus its
// mean from the stream's start to the first compensated output (the locked interval and
// the first revolutions, where the axial calibration measures it). Axial: at the
// calibration rate the axial scale absorbs the bias drift of its revolution window
// (METHOD item 7, docs/method-implementation.md), so the drift the output keeps is the one
// since that window, when the run states it — or, when a standstill refresh of the axial
// bias precedes the window, the one since the last refresh's standing interval.
void add_drift(const std::vector<RunOutput>& run, const Truth& truth, const RunEvents* events,
               const Eigen::Vector3d& drift_th, double T, RunResult& res) {
  const double tau = res.covered;
  const double s0 = run.front().t - run.front().dt;
  double s1 = s0;
  for (const RunOutput& r : run)
    if (r.rm) {
      s1 = r.t;
      break;
    }
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  if (s1 > s0) ref = truth.nb.integral(s0, s1) / (s1 - s0);
  std::optional<AxialWindow> zref;
  if (events && events->axial && events->axial->t1 > events->axial->t0) zref = events->axial;
  if (events)
    for (const AxialRefresh& u : events->refreshes)
      if (u.t <= res.a + 1e-9) zref = AxialWindow{u.t - u.standing_s, u.t};
  if (zref) {
    res.z_ref = zref;
    ref.z() = truth.nb.integral(zref->t0, zref->t1).z() / (zref->t1 - zref->t0);
  }
  res.drift_eps = Eigen::Vector3d((drift_th / tau - ref) * T);
}

}  // namespace

RunResult evaluate(const std::vector<RunOutput>& run, const TruthSource& src, double start, double T,
                   const Truth* noise_truth, const RunEvents* events) {
  RunResult res;
  // Output minus truth, each output against the truth's integral over its own [t − dt, t].
  Eigen::Vector3d err_th = Eigen::Vector3d::Zero(), err_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d noise_th = Eigen::Vector3d::Zero(), noise_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift_th = Eigen::Vector3d::Zero();
  const bool with_noise = noise_truth && noise_truth->has_noise;
  const bool with_drift = noise_truth && noise_truth->has_drift;
  bool started = false;
  for (const RunOutput& r : run) {
    const double r0 = r.t - r.dt;
    if (r0 < start - 1e-9) continue;
    if (!started) {
      res.a = r0;
      started = true;
    }
    err_th += r.dth - src.w(r0, r.t);
    err_v += r.dv - src.f(r0, r.t);
    if (with_noise) {
      noise_th += noise_truth->nw.integral(r0, r.t);
      noise_v += noise_truth->nf.integral(r0, r.t);
    }
    if (with_drift) drift_th += noise_truth->nb.integral(r0, r.t);
    res.b = r.t;
    res.covered += r.dt;
    ++res.outputs;
    if (res.covered > 0) {
      const ErrorGrowth g = error_growth(err_th / res.covered, err_v / res.covered, res.covered);
      res.curve.push_back({res.b - res.a, g.eps, g.dv, g.ds});
    }
    if (res.b - res.a >= T - 1e-9) break;
  }
  const double tau = res.covered;
  if (res.outputs == 0 || tau <= 0) return res;
  res.dw = err_th / tau;
  res.da = err_v / tau;
  res.at_T = error_growth(res.dw, res.da, T);
  if (with_noise) res.noise = error_growth(noise_th / tau, noise_v / tau, T);
  if (with_drift) add_drift(run, *noise_truth, events, drift_th, T, res);
  return res;
}

double acc_inplane_mg(const RunResult& r) {
  return std::sqrt(0.5 * (r.da.x() * r.da.x() + r.da.y() * r.da.y())) * m_s2_to_mg;
}

double acc_inplane_worst_mg(const RunResult& r) {
  return std::max(std::abs(r.da.x()), std::abs(r.da.y())) * m_s2_to_mg;
}

}  // namespace rimu::eval
