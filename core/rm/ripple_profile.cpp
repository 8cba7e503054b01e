#include "core/rm/ripple_profile.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace rimu {
namespace {

Eigen::Matrix<double, RippleProfile::kParams, 1> basis(double theta) {
  Eigen::Matrix<double, RippleProfile::kParams, 1> b;
  b(0) = 1.0;
  const double c1 = std::cos(theta), s1 = std::sin(theta);
  double c = c1, s = s1;
  for (int k = 0; k < RippleProfile::kHarmonics; ++k) {
    b(1 + 2 * k) = c;
    b(2 + 2 * k) = s;
    const double cn = c * c1 - s * s1, sn = s * c1 + c * s1;  // angle addition: (k+2)θ
    c = cn;
    s = sn;
  }
  return b;
}
}  // namespace

void RippleProfile::add(double theta, double w_over_omega) {
  if (!std::isfinite(theta) || !std::isfinite(w_over_omega)) return;
  const auto b = basis(theta);
  seg_n_.noalias() += b * b.transpose();
  seg_h_ += w_over_omega * b;
}

void RippleProfile::drop_segment() {
  seg_n_.setZero();
  seg_h_.setZero();
}

void RippleProfile::commit_segment(int magnets) {
  n_ += seg_n_;
  h_ += seg_h_;
  drop_segment();
  segs_ += 1.0;
  const int revs = static_cast<int>(segs_ / (magnets > 0 ? magnets : 1));
  if (revs != revs_) {
    revs_ = revs;
    if (revs_ >= kMinRevs && revs_ > loaded_revs_) build();
  }
}

void RippleProfile::relearn() {
  n_.setZero();
  h_.setZero();
  drop_segment();
  segs_ = 0.0;
  revs_ = 0;
  loaded_revs_ = 0;
}

void RippleProfile::build() {
  const Eigen::LDLT<Eigen::Matrix<double, kParams, kParams>> ldlt(n_);
  if (ldlt.info() != Eigen::Success) return;
  const Coefficients x = ldlt.solve(h_);
  if (!x.allFinite() || !(x(0) > 0.0)) return;
  if (use(x / x(0))) used_revs_ = revs_;  // r = 1 + …: the mean rate is Ω_seg's job
}

bool RippleProfile::load(const Coefficients& c, int revs) {
  if (revs <= 0 || !c.allFinite() || c(0) != 1.0 || !use(c)) return false;
  used_revs_ = loaded_revs_ = revs;
  return true;
}

bool RippleProfile::use(const Coefficients& c) {
  // A ripple the motor could not have (|r − 1| > max_ripple anywhere) is a fit gone wrong:
  // not used. G at the nodes by Simpson's rule on 1/r (the midpoints too).
  std::array<double, kTable + 1> inv_r{};
  const double h = two_pi / kTable;
  for (int i = 0; i <= kTable; ++i) {
    const double r = basis(h * i).dot(c);
    if (!(std::abs(r - 1.0) <= max_ripple)) return false;
    inv_r[static_cast<std::size_t>(i)] = 1.0 / r;
  }
  std::array<double, kTable + 1> g{};
  for (std::size_t i = 1; i <= kTable; ++i) {
    const double r_mid = basis(h * (static_cast<double>(i) - 0.5)).dot(c);
    if (!(std::abs(r_mid - 1.0) <= max_ripple)) return false;
    g[i] = g[i - 1] + h / 6.0 * (inv_r[i - 1] + 4.0 / r_mid + inv_r[i]);
  }
  // G⁻¹ at equal steps of G (the start of its Newton step): walk the increasing G once.
  const double full = g[kTable];
  std::size_t i = 0;
  for (std::size_t j = 0; j <= kTable; ++j) {
    const double y = full * static_cast<double>(j) / kTable;
    while (i + 1 < kTable && g[i + 1] < y) ++i;
    const double f = std::clamp((y - g[i]) / (g[i + 1] - g[i]), 0.0, 1.0);
    inv_[j] = h * (static_cast<double>(i) + f);
  }
  table_ = g;
  inv_r_ = inv_r;
  coef_ = c;
  valid_ = true;
  return true;
}

double RippleProfile::g(double theta) const {
  if (!valid_) return theta;
  const double turns = std::floor(theta / two_pi);
  const double u = (theta - turns * two_pi) / two_pi * kTable;
  const std::size_t i = static_cast<std::size_t>(std::clamp(static_cast<int>(u), 0, kTable - 1));
  const double f = u - static_cast<double>(i), h = two_pi / kTable;
  // Cubic Hermite between the nodes with the exact slopes 1/r: G' agrees with 1/r to O(h³),
  // so θ̂ and its rate (PlatformAngle) stay one curve.
  const double f2 = f * f, f3 = f2 * f;
  const double gi = (2 * f3 - 3 * f2 + 1) * table_[i] + (f3 - 2 * f2 + f) * h * inv_r_[i] +
                    (-2 * f3 + 3 * f2) * table_[i + 1] + (f3 - f2) * h * inv_r_[i + 1];
  return turns * table_[kTable] + gi;
}

double RippleProfile::theta_of_g(double y) const {
  if (!valid_) return y;
  const double full = table_[kTable];
  const double turns = std::floor(y / full);
  const double u = (y - turns * full) / full * kTable;
  const int j = std::clamp(static_cast<int>(u), 0, kTable - 1);
  const double f = u - j;
  double th = turns * two_pi + inv_[static_cast<std::size_t>(j)] +
              f * (inv_[static_cast<std::size_t>(j + 1)] - inv_[static_cast<std::size_t>(j)]);
  th -= (g(th) - y) * rate_factor(th);  // one Newton step on dG/dθ = 1/r(θ)
  return th;
}

double RippleProfile::rate_factor(double theta) const { return valid_ ? basis(theta).dot(coef_) : 1.0; }

double RippleProfile::centre_fraction(double magnet, double half_width) const {
  if (!valid_ || half_width == 0.0) return 0.5;
  const double lo = g(magnet - half_width), hi = g(magnet + half_width);
  const double f = (g(magnet) - lo) / (hi - lo);
  return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.5;
}

double RippleProfile::theta(const PhaseSegment& seg, double t, double g0, double g1) const {
  const double T = seg.duration();
  if (!(T > 0.0)) return seg.alpha0;
  const double frac = std::clamp((t - seg.t0) / T, 0.0, 1.0);
  const double target = g0 + frac * (g1 - g0);
  if (!valid_) return target;  // G(θ) = θ: a constant rate
  // G is monotonic: bisection-free inversion by Newton steps on dG/dθ = 1/r(θ).
  double th = seg.alpha0 + frac * seg.delta;
  for (int it = 0; it < 4; ++it) th -= (g(th) - target) * rate_factor(th);
  return th;
}

SegmentPhase::SegmentPhase(const PhaseSegment& s) : seg_(s), model_(s.ripple != nullptr) {
  if (model_) {
    g0_ = s.ripple->g(s.alpha0);
    g1_ = s.ripple->g(s.alpha0 + s.delta);
  }
}

double SegmentPhase::theta(double a, double t) const {
  return model_ ? seg_.ripple->theta(seg_, t, g0_, g1_) : PhaseModel::theta(seg_, a);
}

double SegmentPhase::rate(double w, double theta) const {
  if (!model_) return seg_.scale() * w;
  const double T = seg_.duration();
  return T > 0.0 ? (g1_ - g0_) / T * seg_.ripple->rate_factor(theta) : 0.0;
}

}  // namespace rimu
