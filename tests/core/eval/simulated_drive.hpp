#pragma once
// The simulator's truth of a short drive (ideal sensors: only the truth is used), for the
// navigation yardsticks' tests.
#include "core/eval/nav_evaluation.hpp"
#include "core/sim/simulator.hpp"
#include "core/sim/truth_increments.hpp"

namespace rimu::eval {

inline NavTruth simulated_drive(double latitude_deg, sim::Mounting mounting, double duration_s, bool exact = true) {
  sim::SimOptions o;
  o.duration_s = duration_s;
  o.platform.locked_s = 1.0;
  o.platform.ramp_s = 0.5;
  o.vehicle.profile = sim::DriveProfile::drive;
  o.vehicle.mounting = mounting;
  o.vehicle.standstill_s = 2.0;
  o.vehicle.latitude_deg = latitude_deg;
  o.seed = 5;
  sim::Simulator s(o);
  NavTruth truth;
  truth.earth.omega = s.vehicle().earth_rate_used();
  truth.earth.gravity_offset = s.vehicle().gravity_offset();
  sim::TruthIncrements inc(s.vehicle());
  double t_prev = 0.0;
  sim::SimStep step;
  while (s.next(step)) {
    const sim::SimSample& x = step.sample;
    if (exact) {
      const sim::TruthIncrements::Increment k = inc.over(t_prev, x.t_sim);
      truth.dth.push_back(k.dth);
      truth.dv.push_back(k.dv);
      t_prev = x.t_sim;
    }
    truth.t.push_back(x.t);
    NavState st;
    st.pos = x.position;
    st.vel = x.velocity;
    st.att = Eigen::Quaterniond(x.attitude);
    truth.state.push_back(st);
    truth.w.push_back(x.true_w);
    truth.f.push_back(x.true_f);
    if (!x.standing && !truth.first_moving) truth.first_moving = x.t;
  }
  return truth;
}

}  // namespace rimu::eval
