#include "core/eval/variance_check.hpp"

namespace rimu::eval {

VarianceCheck check_variances(const std::vector<RunOutput>& run, const TruthSource& src, double a, double b,
                              VarianceSelection which) {
  VarianceCheck c;
  const bool want_rm = which == VarianceSelection::compensated;
  for (const RunOutput& r : run) {
    const double r0 = r.t - r.dt;
    if (!r.has_var || r.rm != want_rm || r0 < a - 1e-9 || r.t > b + 1e-9) continue;
    const Eigen::Vector3d e_th = r.dth - src.w(r0, r.t);
    const Eigen::Vector3d e_v = r.dv - src.f(r0, r.t);
    c.dth_var += r.dth_var;
    c.dv_var += r.dv_var;
    c.dth_mse += e_th.cwiseProduct(e_th);
    c.dv_mse += e_v.cwiseProduct(e_v);
    ++c.outputs;
  }
  if (c.outputs > 0) {
    const double n = static_cast<double>(c.outputs);
    c.dth_var /= n;
    c.dv_var /= n;
    c.dth_mse /= n;
    c.dv_mse /= n;
  }
  return c;
}

}  // namespace rimu::eval
