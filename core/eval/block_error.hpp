#pragma once
// Errors that follow the motion (rimuctl eval): a run's error over short blocks of its
// outputs, beyond what the sensor's own white noise and gyro bias instability put there.
// Eq. (3) scores the mean error over T; a zero-mean error that follows the motion (a lag,
// a platform angle that wobbles with the road) leaves that mean alone but costs a strapdown
// integration as much as a bias does. Its spread over blocks of a few seconds shows it.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/eval/run_evaluation.hpp"

namespace rimu::eval {

/// The blocks of one kind (the truth moving throughout, or standing throughout).
struct BlockSpread {
  std::size_t blocks = 0;
  /// Mean and standard deviation over the blocks of each block's mean error
  /// [rad/s, m/s²], body frame.
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero(), gyro_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero(), acc_std = Eigen::Vector3d::Zero();
};

struct BlockErrors {
  double block_s = 0;
  /// Whether the truth's realised white noise (nw, nf) and gyro bias instability (nb) were
  /// taken out of each block's error.
  bool noise_removed = false, drift_removed = false;
  BlockSpread moving, standing;
};

/// Cuts the compensated outputs that lie in [a, b] into consecutive blocks of at least
/// `block_s` seconds of contiguous outputs (a gap or a pass-through output ends a block and
/// drops it), and scores each block against the truth: (Σ dth − ∫ω − Δnw − Δnb)/τ and
/// (Σ dv − ∫f − Δnf)/τ. A block counts as moving (standing) when the truth's `standing` flag
/// says so over all of it; blocks across a change count in neither.
BlockErrors block_errors(const std::vector<RunOutput>& run, const Truth& truth, double a, double b,
                         double block_s = 2.0);

}  // namespace rimu::eval
