#pragma once
// The simulator's truth of a short drive (ideal sensors: only the truth is used), for the
// navigation yardsticks' tests.
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/eval/nav_evaluation.hpp"
#include "core/sim/simulator.hpp"
#include "core/sim/truth_increments.hpp"
#include "tests/support/run_process.hpp"
#include "tests/support/shared_files.hpp"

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

namespace detail {

/// NavTruth as raw doubles (the same program writes and reads them: bit for bit).
class TruthBytes {
 public:
  std::string bytes;
  void put(double x) { bytes.append(reinterpret_cast<const char*>(&x), sizeof x); }
  void put(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  double get_double() {
    double x;
    if (at_ + sizeof x > bytes.size()) throw std::runtime_error("shared drive: truncated");
    std::memcpy(&x, bytes.data() + at_, sizeof x);
    at_ += sizeof x;
    return x;
  }
  Eigen::Vector3d get_vector() {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = get_double();
    return v;
  }
  std::size_t get_size() { return static_cast<std::size_t>(get_double()); }

 private:
  std::size_t at_ = 0;
};

inline std::string truth_bytes(const NavTruth& t) {
  TruthBytes b;
  b.put(static_cast<double>(t.t.size()));
  for (std::size_t i = 0; i < t.t.size(); ++i) {
    b.put(t.t[i]);
    b.put(t.state[i].pos);
    b.put(t.state[i].vel);
    for (int k = 0; k < 4; ++k) b.put(t.state[i].att.coeffs()[k]);
    b.put(t.w[i]);
    b.put(t.f[i]);
  }
  for (const std::vector<Eigen::Vector3d>* v : {&t.dth, &t.dv, &t.gyro_instability}) {
    b.put(static_cast<double>(v->size()));
    for (const Eigen::Vector3d& x : *v) b.put(x);
  }
  b.put(t.earth.omega);
  b.put(t.earth.gravity_offset);
  b.put(t.first_moving ? 1.0 : 0.0);
  b.put(t.first_moving.value_or(0.0));
  return b.bytes;
}

inline NavTruth truth_from_bytes(std::string bytes) {
  TruthBytes b;
  b.bytes = std::move(bytes);
  NavTruth t;
  const std::size_t n = b.get_size();
  for (std::size_t i = 0; i < n; ++i) {
    t.t.push_back(b.get_double());
    NavState st;
    st.pos = b.get_vector();
    st.vel = b.get_vector();
    for (int k = 0; k < 4; ++k) st.att.coeffs()[k] = b.get_double();
    t.state.push_back(st);
    t.w.push_back(b.get_vector());
    t.f.push_back(b.get_vector());
  }
  for (std::vector<Eigen::Vector3d>* v : {&t.dth, &t.dv, &t.gyro_instability}) {
    const std::size_t m = b.get_size();
    for (std::size_t i = 0; i < m; ++i) v->push_back(b.get_vector());
  }
  t.earth.omega = b.get_double();
  t.earth.gravity_offset = b.get_double();
  const bool moving = b.get_double() != 0.0;
  const double first = b.get_double();
  if (moving) t.first_moving = first;
  return t;
}

}  // namespace detail

/// simulated_drive(), made once per build and shared by the test processes that ask for the
/// same drive (tests/support/shared_files.hpp: ctest runs each test in a process of its own).
inline NavTruth shared_simulated_drive(double latitude_deg, sim::Mounting mounting, double duration_s,
                                       bool exact = true) {
  const std::vector<std::string> key = {std::to_string(latitude_deg), std::to_string(static_cast<int>(mounting)),
                                        std::to_string(duration_s), exact ? "exact" : "trapezoid"};
  const test::SharedFiles f = test::shared_files("simulated-drive", key, [&](const std::filesystem::path& d) {
    std::ofstream out(d / "truth.bin", std::ios::binary);
    out << detail::truth_bytes(simulated_drive(latitude_deg, mounting, duration_s, exact));
    return out ? std::string() : "cannot write " + (d / "truth.bin").string();
  });
  if (!f.error.empty()) throw std::runtime_error("shared drive: " + f.error);
  return detail::truth_from_bytes(test::read_file((f.dir / "truth.bin").string()));
}

}  // namespace rimu::eval
