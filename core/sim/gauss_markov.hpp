#pragma once
// First-order Gauss–Markov process: the simulator's model of bias instability.
//
//   db/dt = −b/τc + w(t),   stationary standard deviation σ, correlation time τc,
//   autocorrelation R(T) = σ² exp(−|T|/τc).
//
// Sizing from a datasheet "bias instability" B. The Allan variance of this process is
// (average over two adjacent windows of length τ, x = τ/τc):
//
//   σ_A²(τ) = σ² (2x − 3 + 4e^(−x) − e^(−2x)) / x²
//
// (Var of one window mean = 2σ²(x − 1 + e^(−x))/x², covariance of adjacent means
// = σ²(1 − e^(−x))²/x², σ_A² = Var − Cov). It rises like σ·√(τ/(3τc)) for τ ≪ τc, falls like
// σ·√(2τc/τ) for τ ≫ τc and peaks at x* ≈ 1.8926 with σ_A = 0.61736·σ (in terms of the
// driving noise density q, σ = q·√(τc/2): peak = 0.4365·q·√τc). We take the datasheet figure as
// the Allan-deviation floor that the process produces, i.e. its peak: σ = B / 0.61736.
// (If a datasheet quotes B in the IEEE-952 flicker convention, floor = 0.664·B: scale first.)
#include "core/sim/rng.hpp"

namespace rimu::sim {

/// Peak Allan deviation of a GM process divided by its σ, and where it lies (τ / τc).
inline constexpr double gm_adev_peak_ratio = 0.6173643;
inline constexpr double gm_adev_peak_tau_ratio = 1.8926;

/// σ of a GM process whose Allan-deviation peak equals the bias instability B.
inline double gm_sigma_for_bias_instability(double b) { return b / gm_adev_peak_ratio; }

/// Exact Allan deviation of a GM process (σ, τc) at averaging time τ.
double gm_allan_deviation(double sigma, double tau_c, double tau);

/// One axis of a GM process, discretised exactly on a fixed step Δt:
/// b[k+1] = φ·b[k] + σ·√(1 − φ²)·u[k], φ = exp(−Δt/τc), u ~ N(0, 1).
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_c, double dt);

  /// Draws the initial value from the stationary distribution N(0, σ²).
  void start(Rng& rng);
  /// Advances one step and returns the new value.
  double step(Rng& rng);
  double value() const { return value_; }
  double sigma() const { return sigma_; }

 private:
  double sigma_ = 0.0;
  double phi_ = 0.0;
  double drive_ = 0.0;  ///< σ·√(1 − φ²)
  double value_ = 0.0;
};

}  // namespace rimu::sim
