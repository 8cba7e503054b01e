#include "core/sim/allan_deviation.hpp"

#include <cmath>
#include <vector>

namespace rimu::sim {

double allan_deviation(std::span<const double> y, double dt, std::size_t m) {
  const std::size_t n = y.size();
  if (m == 0 || n < 2 * m + 1) return 0.0;
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + y[i] * dt;
  const double tau = static_cast<double>(m) * dt;
  double sum = 0.0;
  const std::size_t terms = n + 1 - 2 * m;
  for (std::size_t k = 0; k < terms; ++k) {
    const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(terms)));
}

}  // namespace rimu::sim
