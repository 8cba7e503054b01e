#include "core/rm/mode_error.hpp"

namespace rimu {

void ModeErrorEstimate::add(const Vector6d& excess, const Vector6d& noise_sd) {
  if (!excess.allFinite() || !noise_sd.allFinite()) return;
  mean_ = any_ ? (1.0 - weight) * mean_ + weight * excess : excess;
  mean_sd_ = any_ ? (1.0 - weight) * mean_sd_ + weight * noise_sd : noise_sd;
  any_ = true;
}

}  // namespace rimu
