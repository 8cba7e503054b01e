#include "core/rm/increment_variance.hpp"

#include <algorithm>
#include <cmath>

namespace rimu {
namespace {

/// Var of the process's mean over a window of T = x·τc, over σ²: 2(x − 1 + e^−x)/x².
double window_mean_var(double x) {
  if (x < 1e-3) return 1.0 - x / 3.0 + x * x / 12.0;  // the series: the closed form cancels
  return 2.0 * (x + std::expm1(-x)) / (x * x);
}

/// Cov(b(t), mean of b over [a, b]) over σ²: (1/T)∫ e^(−|t − s|/τ) ds.
double window_cov(double t, double a, double b, double tau) {
  const double T = b - a;
  if (t >= b) return tau / T * (std::exp(-(t - b) / tau) - std::exp(-(t - a) / tau));
  if (t <= a) return tau / T * (std::exp(-(a - t) / tau) - std::exp(-(b - t) / tau));
  return tau / T * (2.0 - std::exp(-(t - a) / tau) - std::exp(-(b - t) / tau));
}

}  // namespace

double TriadErrorModel::gm_sigma() const { return bias_instability / gm_adev_peak_over_sigma; }

double IncrementVariance::bias_error_var(const TriadErrorModel& m, const BiasReference& ref, double t) {
  const double s2 = m.gm_sigma() * m.gm_sigma();
  if (!ref.valid || !(ref.window_s > 0.0)) return m.spread * m.spread + s2;
  const double T = ref.window_s, tau = m.corr_time_s;
  if (ref.tracked_var >= 0.0) return ref.tracked_var + s2 * (1.0 - std::exp(-2.0 * std::abs(t - ref.end_t) / tau)) + ref.absorbed_var;
  const double white = m.noise_density * m.noise_density / T;
  const double drift = s2 * (1.0 + window_mean_var(T / tau) - 2.0 * window_cov(t, ref.end_t - T, ref.end_t, tau));
  return white + std::max(0.0, drift) + ref.absorbed_var;
}

double IncrementVariance::turn_factor(double turn) {
  const double a = std::abs(turn);
  if (a < 1e-4) return 1.0 - a * a / 12.0;
  return 2.0 * (1.0 - std::cos(a)) / (a * a);
}

void IncrementVariance::apply(Output& out, double t, const IncrementExposure& x, const BiasReference& in_plane,
                              const BiasReference& axial, const BiasReference& axial_acc) const {
  const double t_mid = t - 0.5 * out.dt;
  const double dt2 = out.dt * out.dt;
  const double g = turn_factor(x.turn);
  const auto triad = [&](const TriadErrorModel& m, const BiasReference& z_ref, double z_white_s,
                         const Eigen::Vector3d& extra, Eigen::Vector3d& var) {
    const double n2 = m.noise_density * m.noise_density;
    const double white = n2 * x.white_s;
    // The in-plane prior is the same for x and y, so the held platform angle of a
    // pass-through output does not mix anything; an estimate's error turns with S.
    const double xy = bias_error_var(m, in_plane, t_mid) * (in_plane.valid ? g : 1.0);
    var.x() = white + dt2 * xy + extra.x();
    var.y() = white + dt2 * xy + extra.y();
    var.z() = n2 * z_white_s + extra.z() + dt2 * bias_error_var(m, z_ref, t_mid);
  };
  triad(gyro_, axial, x.axial_white_s >= 0.0 ? x.axial_white_s : x.white_s, x.dth_extra, out.dth_var);
  triad(acc_, axial_acc, x.white_s, x.dv_extra, out.dv_var);
  out.has_var = true;
}

}  // namespace rimu
