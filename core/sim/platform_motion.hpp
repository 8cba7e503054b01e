#pragma once
// The platform's angle θ(t): a commanded rate (locked at magnet 0, spin-up ramp, later
// changes) times a rate ripple that depends on the angle,
//
//   dθ/dt = r(t) · (1 + Σ a_k sin(k·θ + φ_k)),
//
// integrated with RK4 in substeps of at most 1 ms that never straddle a kink of r(t). Between
// two substep ends θ is a cubic Hermite curve (θ and dθ/dt at both ends), accurate to ~1e-12 rad,
// so reed-switch edges are found in continuous time to far better than 1 µs.
#include <algorithm>
#include <vector>

#include "core/sim/rate_schedule.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

/// The platform at one instant.
struct PlatformState {
  double t = 0.0;      ///< simulation time [s] (0 = first sample)
  double theta = 0.0;  ///< angle of S about the axis, unwrapped [rad]; 0 at magnet 0's nominal place
  double rate = 0.0;   ///< dθ/dt [rad/s]
  double accel = 0.0;  ///< d²θ/dt² [rad/s²]
};

/// θ at time t between two substep ends a and b (cubic Hermite).
double hermite_angle(const PlatformState& a, const PlatformState& b, double t);

class PlatformMotion {
 public:
  static constexpr double default_max_step = 1e-3;

  explicit PlatformMotion(const PlatformOptions& options, double max_step = default_max_step);

  /// The state at the end of the last substep. At a step change of the commanded rate
  /// (ramp 0) its rate is the one before the step; make_state(t, θ) gives the one after.
  const PlatformState& state() const { return state_; }
  const RateSchedule& schedule() const { return schedule_; }

  /// The platform's state at (t, θ): rate and acceleration from the equation of motion.
  PlatformState make_state(double t, double theta) const;

  /// Advances to t1 (≥ state().t); calls on_substep(from, to) for every substep.
  template <class OnSubstep>
  void advance_to(double t1, OnSubstep&& on_substep) {
    while (state_.t < t1) {
      double next = std::min(t1, state_.t + max_step_);
      const std::vector<double>& bp = schedule_.breakpoints();
      while (next_breakpoint_ < bp.size() && bp[next_breakpoint_] <= state_.t) ++next_breakpoint_;
      if (next_breakpoint_ < bp.size() && bp[next_breakpoint_] < next) next = bp[next_breakpoint_];
      const PlatformState from = state_;
      state_ = rk4(from, next);
      on_substep(from, state_);
    }
  }

 private:
  double ripple_factor(double theta) const;  ///< 1 + Σ a_k sin(kθ + φ_k)
  double ripple_slope(double theta) const;   ///< d/dθ of the above
  PlatformState rk4(const PlatformState& s, double t1) const;

  struct Harmonic {
    double k = 1.0;
    double amplitude = 0.0;
    double phase = 0.0;
  };
  RateSchedule schedule_;
  std::vector<Harmonic> ripple_;
  double max_step_;
  PlatformState state_;
  std::size_t next_breakpoint_ = 0;
};

}  // namespace rimu::sim
