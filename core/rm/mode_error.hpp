#pragma once
// What `paper` and `continuous` leave out of an increment by their own approximations
// (METHOD.md "Output modes"; docs/consumers.md "Variances"), measured on the samples: per
// axis the mean square of the rate error the mode made against the same samples taken
// the way `increment` takes them (trapezoid integral, the closed segment's phase), beyond
// the white noise that difference holds. On a standing platform it is ~0; on a moving
// vehicle it is how the body's motion changed within the interval. The published
// variance adds dt² × this (IncrementExposure::extra).
#include <cmath>

#include "core/rm/compensator.hpp"

namespace rimu {

class ModeErrorEstimate {
 public:
  /// One measurement: per axis (acc x, y, z, gyr x, y, z) the mean squared rate error of
  /// the outputs it covers less its noise share [unit²/s²] (may be < 0: noise), and the
  /// standard deviation of that noise in it [unit²/s²].
  void add(const Vector6d& excess, const Vector6d& noise_sd);
  /// The running mean of the last few measurements less what their noise alone would
  /// leave in it (one standard deviation of the mean), floored at 0 [unit²/s²]. On a
  /// standing platform the measurements are noise around 0; a floor at 0 alone would
  /// keep a part of that noise (+20 % on `paper`'s standing variances).
  Vector6d rate_var() const { return (mean_ - mean_sd_ * std::sqrt(weight / (2.0 - weight))).cwiseMax(0.0); }

 private:
  /// Each measurement's weight: a memory of about four (outputs in `paper`, segments in
  /// `continuous`), short against a braking or a turn. The mean's variance is
  /// weight/(2 − weight) of one measurement's.
  static constexpr double weight = 0.25;
  Vector6d mean_ = Vector6d::Zero();
  Vector6d mean_sd_ = Vector6d::Zero();
  bool any_ = false;
};

}  // namespace rimu
