#include "core/rm/ripple_profile.hpp"

#include <Eigen/Cholesky>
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
    if (revs_ >= kMinRevs) build();
  }
}

void RippleProfile::build() {
  const Eigen::LDLT<Eigen::Matrix<double, kParams, kParams>> ldlt(n_);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::Matrix<double, kParams, 1> x = ldlt.solve(h_);
  if (!x.allFinite() || !(x(0) > 0.0)) return;
  const Eigen::Matrix<double, kParams, 1> c = x / x(0);  // r = 1 + …: the mean rate is Ω_seg's job
  // A ripple the motor could not have (r ≤ 0.5 anywhere) is a fit gone wrong: not used.
  std::array<double, kTable + 1> inv{};
  for (int i = 0; i <= kTable; ++i) {
    const double r = basis(two_pi * i / kTable).dot(c);
    if (!(r > 0.5)) return;
    inv[static_cast<std::size_t>(i)] = 1.0 / r;
  }
  table_[0] = 0.0;
  const double h = two_pi / kTable;
  for (int i = 1; i <= kTable; ++i)
    table_[static_cast<std::size_t>(i)] = table_[static_cast<std::size_t>(i - 1)] +
                                           0.5 * h * (inv[static_cast<std::size_t>(i - 1)] + inv[static_cast<std::size_t>(i)]);
  coef_ = c;
  valid_ = true;
}

double RippleProfile::g(double theta) const {
  const double turns = std::floor(theta / two_pi);
  const double u = (theta - turns * two_pi) / two_pi * kTable;
  const int i = std::min(static_cast<int>(u), kTable - 1);
  const double f = u - i;
  const double gi = table_[static_cast<std::size_t>(i)] +
                    f * (table_[static_cast<std::size_t>(i + 1)] - table_[static_cast<std::size_t>(i)]);
  return turns * table_[kTable] + gi;
}

double RippleProfile::theta(const PhaseSegment& seg, double t, double g0, double g1) const {
  const double T = seg.duration();
  if (!valid_ || !(T > 0.0)) return seg.alpha0;
  const double frac = std::clamp((t - seg.t0) / T, 0.0, 1.0);
  const double target = g0 + frac * (g1 - g0);
  // G is monotonic: bisection-free inversion by Newton steps on dG/dθ = 1/r(θ).
  double th = seg.alpha0 + frac * seg.delta;
  for (int it = 0; it < 4; ++it) {
    const double r = basis(th).dot(coef_);
    th -= (g(th) - target) * r;
  }
  return th;
}

SegmentPhase::SegmentPhase(const PhaseSegment& s) : seg_(s), model_(s.ripple && s.ripple->valid()) {
  if (model_) {
    g0_ = s.ripple->g(s.alpha0);
    g1_ = s.ripple->g(s.alpha0 + s.delta);
  }
}

double SegmentPhase::theta(double a, double t) const {
  return model_ ? seg_.ripple->theta(seg_, t, g0_, g1_) : PhaseModel::theta(seg_, a);
}

}  // namespace rimu
