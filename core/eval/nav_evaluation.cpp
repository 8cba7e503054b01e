#include "core/eval/nav_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/earth_model.hpp"
#include "core/units.hpp"

namespace rimu::eval {
namespace {

/// Standard normal draws from a fixed-seed mt19937_64, Box–Muller written out
/// (std::normal_distribution differs between standard libraries).
class NormalDraws {
 public:
  explicit NormalDraws(std::uint64_t seed) : gen_(seed) {}
  double operator()() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), phi = two_pi * uniform();
    spare_ = r * std::sin(phi);
    have_ = true;
    return r * std::cos(phi);
  }

 private:
  double uniform() { return (static_cast<double>(gen_() >> 11) + 0.5) * 0x1.0p-53; }
  std::mt19937_64 gen_;
  bool have_ = false;
  double spare_ = 0.0;
};

}  // namespace

std::size_t NavTruth::sample_at_or_after(double at) const {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), at) - t.begin());
}

NavState NavTruth::state_at(double at) const {
  if (t.empty()) return NavState{};
  if (at <= t.front()) return state.front();
  if (at >= t.back()) return state.back();
  const std::size_t i = sample_at_or_after(at);
  if (t[i] == at) return state[i];
  const double u = (at - t[i - 1]) / (t[i] - t[i - 1]);
  const NavState& a = state[i - 1];
  const NavState& b = state[i];
  NavState s;
  s.pos = a.pos + u * (b.pos - a.pos);
  s.vel = a.vel + u * (b.vel - a.vel);
  s.att = a.att.slerp(u, b.att);
  return s;
}

std::vector<NavIncrement> truth_increments(const NavTruth& truth) {
  std::vector<NavIncrement> out;
  const bool exact = truth.dth.size() == truth.t.size() && truth.dv.size() == truth.t.size();
  for (std::size_t i = 1; i < truth.t.size(); ++i) {
    NavIncrement k;
    k.t = truth.t[i];
    k.dt = truth.t[i] - truth.t[i - 1];
    k.dth = exact ? truth.dth[i] : Eigen::Vector3d(0.5 * k.dt * (truth.w[i - 1] + truth.w[i]));
    k.dv = exact ? truth.dv[i] : Eigen::Vector3d(0.5 * k.dt * (truth.f[i - 1] + truth.f[i]));
    out.push_back(k);
  }
  return out;
}

std::vector<NavIncrement> truth_increments_over(const NavTruth& truth, const std::vector<NavIncrement>& intervals) {
  std::vector<NavIncrement> out;
  if (truth.t.size() < 2) return out;
  const std::vector<NavIncrement> inc = truth_increments(truth);
  std::vector<Eigen::Vector3d> cth(truth.t.size(), Eigen::Vector3d::Zero()), cv = cth;
  for (std::size_t i = 1; i < truth.t.size(); ++i) {
    cth[i] = cth[i - 1] + inc[i - 1].dth;
    cv[i] = cv[i - 1] + inc[i - 1].dv;
  }
  auto at = [&](const std::vector<Eigen::Vector3d>& c, double x) -> Eigen::Vector3d {
    const std::size_t i = truth.sample_at_or_after(x);
    if (i == 0) return c.front();
    if (i >= c.size()) return c.back();
    const double u = (x - truth.t[i - 1]) / (truth.t[i] - truth.t[i - 1]);
    return c[i - 1] + u * (c[i] - c[i - 1]);
  };
  for (const NavIncrement& r : intervals) {
    const double a = r.t - r.dt;
    if (!(r.dt > 0.0) || a < truth.t.front() || r.t > truth.t.back()) continue;
    NavIncrement k;
    k.t = r.t;
    k.dt = r.dt;
    k.dth = at(cth, r.t) - at(cth, a);
    k.dv = at(cv, r.t) - at(cv, a);
    out.push_back(k);
  }
  return out;
}

std::vector<NavIncrement> add_white_noise(const std::vector<NavIncrement>& inc, const Eigen::Vector3d& gyro_density,
                                          const Eigen::Vector3d& acc_density, std::uint64_t seed) {
  NormalDraws normal(seed);
  std::vector<NavIncrement> out = inc;
  for (NavIncrement& k : out) {
    const double s = std::sqrt(std::max(0.0, k.dt));
    for (int i = 0; i < 3; ++i) k.dth[i] += gyro_density[i] * s * normal();
    for (int i = 0; i < 3; ++i) k.dv[i] += acc_density[i] * s * normal();
  }
  return out;
}

std::vector<NavIncrement> add_axial_instability(std::vector<NavIncrement> inc, const NavTruth& truth) {
  const std::vector<Eigen::Vector3d>& nb = truth.gyro_instability;
  if (nb.size() != truth.t.size() || inc.size() + 1 != truth.t.size()) return inc;
  for (std::size_t k = 0; k < inc.size(); ++k) inc[k].dth.z() += nb[k + 1].z() - nb[k].z();
  return inc;
}

Eigen::Matrix<double, 5, 1> nav_error_components(const NavState& nav, const NavState& truth) {
  const Eigen::Vector3d d = earth::level_offset(nav.pos, truth.pos);
  const Eigen::Vector3d rot = quaternion_rotation_vector(nav.att * truth.att.conjugate());
  Eigen::Matrix<double, 5, 1> e;
  e << d.x(), d.y(), nav.vel.x() - truth.vel.x(), nav.vel.y() - truth.vel.y(), rot.z();
  return e;
}

namespace {

NavError to_error(const Eigen::Matrix<double, 5, 1>& e) {
  return {std::hypot(e[0], e[1]), std::hypot(e[2], e[3]), std::abs(e[4])};
}

/// One window's errors at its horizons, interpolated linearly between the outputs around each.
class HorizonScorer {
 public:
  HorizonScorer(double start, const std::vector<double>& horizons) : horizons_(horizons), t_prev_(start) {
    w_.start = start;
    w_.at.assign(horizons.size(), std::nullopt);
    longest_ = *std::max_element(horizons.begin(), horizons.end());
  }
  /// The navigation's state after the output at t; true once the longest horizon is passed.
  bool add(double t, const NavState& nav, const NavTruth& truth) {
    const Eigen::Matrix<double, 5, 1> e = nav_error_components(nav, truth.state_at(t));
    for (std::size_t h = 0; h < horizons_.size(); ++h) {
      const double at = w_.start + horizons_[h];
      if (!w_.at[h] && t >= at) {
        const double u = t > t_prev_ ? (at - t_prev_) / (t - t_prev_) : 1.0;
        w_.at[h] = to_error(e_prev_ + std::clamp(u, 0.0, 1.0) * (e - e_prev_));
      }
    }
    t_prev_ = t;
    e_prev_ = e;
    return t >= w_.start + longest_;
  }
  const NavWindow& window() const { return w_; }

 private:
  std::vector<double> horizons_;
  NavWindow w_;
  double longest_ = 0.0, t_prev_ = 0.0;
  Eigen::Matrix<double, 5, 1> e_prev_ = Eigen::Matrix<double, 5, 1>::Zero();
};

/// The first increment (of dt > 0) whose interval starts at or after `want` (within 1 µs).
std::vector<NavIncrement>::const_iterator first_from(const std::vector<NavIncrement>& inc, double want) {
  auto it = std::lower_bound(inc.begin(), inc.end(), want,
                             [](const NavIncrement& k, double x) { return k.t - k.dt < x - 1e-6; });
  while (it != inc.end() && !(it->dt > 0.0)) ++it;
  return it;
}

}  // namespace

std::vector<NavWindow> evaluate_nav(const std::vector<NavIncrement>& inc, const NavTruth& truth,
                                    const std::vector<double>& starts, const std::vector<double>& horizons) {
  std::vector<NavWindow> out;
  if (truth.empty() || horizons.empty()) return out;
  for (double want : starts) {
    auto it = first_from(inc, want);
    if (it == inc.end()) continue;
    const double start = it->t - it->dt;
    if (start < truth.t.front() || start > truth.t.back()) continue;
    HorizonScorer score(start, horizons);
    Strapdown nav(truth.state_at(start), truth.earth);
    for (; it != inc.end(); ++it) {
      if (!(it->dt > 0.0)) continue;
      if (it->t > truth.t.back()) break;
      nav.update(it->dth, it->dv, it->dt);
      if (score.add(it->t, nav.state(), truth)) break;
    }
    out.push_back(score.window());
  }
  return out;
}

std::vector<NavWindow> evaluate_outages(const std::vector<NavIncrement>& inc, const NavTruth& truth, double start,
                                        std::vector<double> outages, const std::vector<double>& horizons,
                                        const AidingOptions& aiding) {
  std::vector<NavWindow> out;
  if (truth.empty() || horizons.empty() || !(aiding.gnss_period_s > 0.0)) return out;
  auto it = first_from(inc, start);
  if (it == inc.end()) return out;
  const double t0 = it->t - it->dt;
  if (t0 < truth.t.front() || t0 > truth.t.back()) return out;
  std::sort(outages.begin(), outages.end());
  NormalDraws normal(aiding.seed);
  GnssInsFilter filter(truth.state_at(t0), truth.earth, aiding.tuning);
  struct Coasting {
    GnssInsFilter filter;
    HorizonScorer score;
  };
  std::vector<Coasting> coasting;
  std::size_t next_outage = 0;
  double next_fix = t0 + aiding.gnss_period_s;
  for (; it != inc.end(); ++it) {
    if (!(it->dt > 0.0)) continue;
    if (it->t > truth.t.back()) break;
    for (Coasting& c : coasting) c.filter.coast(it->dth, it->dv, it->dt);
    std::erase_if(coasting, [&](Coasting& c) {
      if (!c.score.add(it->t, c.filter.state(), truth)) return false;
      out.push_back(c.score.window());
      return true;
    });
    if (next_outage == outages.size()) {
      if (coasting.empty()) break;
      continue;
    }
    filter.predict(it->dth, it->dv, it->dt);
    if (it->t >= next_fix - 1e-9) {
      // The truth's position at the filter's own time, with the GNSS's white noise.
      const Eigen::Vector3d p = truth.state_at(it->t).pos;
      Eigen::Vector3d noise_enu;  // drawn east, north, up
      noise_enu.x() = aiding.tuning.gnss_horizontal * normal();
      noise_enu.y() = aiding.tuning.gnss_horizontal * normal();
      noise_enu.z() = aiding.tuning.gnss_vertical * normal();
      filter.update_position(p + earth::position_rate(p, noise_enu));  // ENU metres to (φ, λ, h)
      while (next_fix <= it->t + 1e-9) next_fix += aiding.gnss_period_s;
    }
    // Outages that begin here: from now on a copy coasts on the errors it estimated.
    while (next_outage < outages.size() && it->t >= outages[next_outage] - 1e-9) {
      ++next_outage;
      coasting.push_back({filter, HorizonScorer(it->t, horizons)});
    }
  }
  // Windows whose horizons the data does not reach: reported with what they reached.
  for (const Coasting& c : coasting) out.push_back(c.score.window());
  std::sort(out.begin(), out.end(), [](const NavWindow& a, const NavWindow& b) { return a.start < b.start; });
  return out;
}

NavSummary summarise_nav(const std::vector<NavWindow>& windows, std::size_t horizons) {
  NavSummary s;
  s.pos_h.resize(horizons);
  s.vel_h.resize(horizons);
  s.heading.resize(horizons);
  auto add = [](NavStat& st, double x) {
    ++st.n;
    st.mean += x;
    st.rms += x * x;
    st.max = std::max(st.max, x);
  };
  for (const NavWindow& w : windows) {
    for (std::size_t h = 0; h < horizons && h < w.at.size(); ++h) {
      if (!w.at[h]) continue;
      add(s.pos_h[h], w.at[h]->pos_h);
      add(s.vel_h[h], w.at[h]->vel_h);
      add(s.heading[h], w.at[h]->heading);
    }
  }
  for (auto* v : {&s.pos_h, &s.vel_h, &s.heading}) {
    for (NavStat& st : *v) {
      if (st.n == 0) continue;
      st.mean /= static_cast<double>(st.n);
      st.rms = std::sqrt(st.rms / static_cast<double>(st.n));
    }
  }
  return s;
}

std::vector<double> nav_window_starts(const NavTruth& truth, double first, double every, double longest, double last) {
  std::vector<double> out;
  if (truth.empty() || !(every > 0.0)) return out;
  for (double s = first; s + longest <= last + 1e-9; s += every) {
    const std::size_t i = truth.sample_at_or_after(s - 1e-9);
    if (i >= truth.t.size() || truth.t[i] + longest > last + 1e-9) break;
    out.push_back(truth.t[i]);
  }
  return out;
}

}  // namespace rimu::eval
