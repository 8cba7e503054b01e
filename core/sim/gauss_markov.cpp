#include "core/sim/gauss_markov.hpp"

#include <cmath>

namespace rimu::sim {

double gm_allan_deviation(double sigma, double tau_c, double tau) {
  const double x = tau / tau_c;
  if (x < 1e-4) {
    // Series of the bracket for small x: 2x³/3 − x⁴/2 + …  →  σ_A² ≈ σ²·(2x/3)·(1 − 3x/4).
    return sigma * std::sqrt(2.0 * x / 3.0 * (1.0 - 0.75 * x));
  }
  const double bracket = 2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x);
  return sigma * std::sqrt(bracket) / x;
}

GaussMarkov::GaussMarkov(double sigma, double tau_c, double dt)
    : sigma_(sigma), phi_(std::exp(-dt / tau_c)), drive_(sigma * std::sqrt(-std::expm1(-2.0 * dt / tau_c))) {}

void GaussMarkov::start(Rng& rng) {
  value_ = sigma_ > 0.0 ? sigma_ * rng.normal() : 0.0;
}

double GaussMarkov::step(Rng& rng) {
  if (sigma_ > 0.0) value_ = phi_ * value_ + drive_ * rng.normal();
  return value_;
}

}  // namespace rimu::sim
