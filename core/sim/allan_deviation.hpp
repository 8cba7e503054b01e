#pragma once
// Overlapping Allan deviation of a sampled rate (for checking noise models and for evaluators).
#include <cstddef>
#include <span>

namespace rimu::sim {

/// σ_A(τ = m·dt) of the series y (one value per dt), overlapping estimator:
/// σ_A² = Σ_k (Θ[k+2m] − 2Θ[k+m] + Θ[k])² / (2 τ² (N − 2m)),  Θ the running sum of y·dt.
/// 0 when the series is shorter than 2m + 1.
double allan_deviation(std::span<const double> y, double dt, std::size_t m);

}  // namespace rimu::sim
