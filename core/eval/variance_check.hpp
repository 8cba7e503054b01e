#pragma once
// The check of a run's published variances (`dth_var`, `dv_var`) against what its
// increments really erred by: per axis, the mean published variance over the outputs and
// the mean squared error of the same outputs' increments against the truth's integral over
// each one's own (t − dt, t]. A consistent variance makes their ratio ≈ 1.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/eval/run_evaluation.hpp"

namespace rimu::eval {

struct VarianceCheck {
  std::size_t outputs = 0;  ///< outputs that carried variances
  Eigen::Vector3d dth_var = Eigen::Vector3d::Zero(), dth_mse = Eigen::Vector3d::Zero();  ///< [rad²]
  Eigen::Vector3d dv_var = Eigen::Vector3d::Zero(), dv_mse = Eigen::Vector3d::Zero();    ///< [(m/s)²]
  /// Mean published variance / mean squared error (NaN where the error is 0).
  Eigen::Vector3d dth_ratio() const { return dth_var.cwiseQuotient(dth_mse); }
  Eigen::Vector3d dv_ratio() const { return dv_var.cwiseQuotient(dv_mse); }
};

/// Which outputs a check takes.
enum class VarianceSelection { compensated, passthrough };

/// Over the outputs with variances whose intervals lie in [a, b] and whose `rm` matches
/// `which` (compensated: rm true; passthrough: rm false).
VarianceCheck check_variances(const std::vector<RunOutput>& run, const TruthSource& src, double a, double b,
                              VarianceSelection which);

}  // namespace rimu::eval
