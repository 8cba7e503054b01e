#pragma once
// The magnets around the platform and their closure windows: the switch is closed while
// |θ − α_k| < half width for some magnet k (angles wrapped to one turn).
#include <vector>

#include "core/sim/platform_motion.hpp"

namespace rimu::sim {

class MagnetRing {
 public:
  /// `angles` ascending in [0, 2π) apart from small errors; windows must not overlap.
  MagnetRing(std::vector<double> angles, double half_width);

  /// The magnet whose window contains θ, or −1.
  int window_at(double theta) const;
  double angle(int magnet) const { return angles_[static_cast<std::size_t>(magnet)]; }
  int size() const { return static_cast<int>(angles_.size()); }
  double half_width() const { return half_width_; }

  struct Transition {
    double t = 0.0;
    int from = -1;  ///< window left (−1: none)
    int to = -1;    ///< window entered (−1: none)
  };
  /// Window changes between two substep ends (θ between them is the Hermite curve), in time
  /// order, each located to 1e-11 s.
  void transitions(const PlatformState& a, const PlatformState& b, std::vector<Transition>& out) const;

 private:
  std::vector<double> angles_;
  double half_width_;
};

}  // namespace rimu::sim
