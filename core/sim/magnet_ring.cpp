#include "core/sim/magnet_ring.hpp"

#include <cmath>

#include "core/sim/rotations.hpp"

namespace rimu::sim {

MagnetRing::MagnetRing(std::vector<double> angles, double half_width)
    : angles_(std::move(angles)), half_width_(half_width) {}

int MagnetRing::window_at(double theta) const {
  for (std::size_t k = 0; k < angles_.size(); ++k) {
    if (std::abs(wrap_pi(theta - angles_[k])) < half_width_) return static_cast<int>(k);
  }
  return -1;
}

void MagnetRing::transitions(const PlatformState& a, const PlatformState& b, std::vector<Transition>& out) const {
  const int last = window_at(b.theta);
  double t_lo = a.t;
  int current = window_at(a.theta);
  // At most a few changes fit in one substep; the bound only guards against a pathology.
  for (int guard = 0; current != last && guard < 8; ++guard) {
    // Bisection for the first time the window differs from `current`.
    double lo = t_lo, hi = b.t;
    for (int i = 0; i < 100 && hi - lo > 1e-11; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;  // no double left in between
      if (window_at(hermite_angle(a, b, mid)) == current) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    const int next = window_at(hermite_angle(a, b, hi));
    out.push_back(Transition{0.5 * (lo + hi), current, next});
    current = next;
    t_lo = hi;
  }
}

}  // namespace rimu::sim
