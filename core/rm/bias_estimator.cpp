#include "core/rm/bias_estimator.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/units.hpp"

namespace rimu {

namespace {
// Intercept of the 3-parameter fit [1, cosθ, sinθ].
double intercept3(const Eigen::Matrix4d& gram, const Eigen::Vector3d& m) {
  const Eigen::Matrix3d g3 = gram.topLeftCorner<3, 3>();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(g3);
  const Eigen::Vector3d x = ldlt.solve(m);
  return std::isfinite(x(0)) ? x(0) : m(0) / gram(0, 0);
}
}  // namespace

Eigen::Vector4d fit_axis(const Eigen::Matrix4d& gram, const Eigen::Vector4d& moments) {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  const double n = gram(0, 0);
  if (n <= 0.0) return x;
  // q without spread (a perfectly steady rate): its column is 0 and the 4×4 singular.
  if (gram(3, 3) > 1e-14 * n) {
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(gram);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
      x = ldlt.solve(moments);
      if (x.allFinite()) return x;
    }
  }
  const Eigen::Matrix3d g3 = gram.topLeftCorner<3, 3>();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt3(g3);
  x.head<3>() = ldlt3.solve(moments.head<3>());
  x(3) = 0.0;
  if (!x.allFinite()) x = Eigen::Vector4d(moments(0) / n, 0.0, 0.0, 0.0);
  return x;
}

BiasEstimator::BiasEstimator(BiasMethod method) : method_(method) {}

void BiasEstimator::reset() { segs_.clear(); }

std::uint64_t BiasEstimator::add_segment(const HarmonicSums& sums, double known_angle,
                                         double duration, bool usable) {
  const std::uint64_t id = next_id_++;
  if (!usable || sums.n == 0.0) {
    reset();
    return id;
  }
  if (!segs_.empty() && (segs_.back().angle > 0) != (known_angle > 0)) reset();  // direction changed
  segs_.push_back(Seg{sums, known_angle, duration, id});  // full: the oldest goes
  return id;
}

std::size_t BiasEstimator::window_length(double* angle) const {
  double a = 0.0;
  for (std::size_t k = 1; k <= segs_.size(); ++k) {
    a += segs_[segs_.size() - k].angle;
    if (std::abs(a) >= two_pi * (1.0 - 1e-9)) {
      if (angle) *angle = a;
      return k;
    }
  }
  return 0;
}

bool BiasEstimator::window_complete() const { return window_length(nullptr) > 0; }

std::optional<BiasSolution> BiasEstimator::solve() const {
  double angle = 0.0;
  const std::size_t len = window_length(&angle);
  if (len == 0) return std::nullopt;
  // Eq. 12 averages over exactly one revolution.
  if (method_ == BiasMethod::mean && std::abs(std::abs(angle) - two_pi) > 1e-6) return std::nullopt;
  BiasSolution sol;
  double duration = 0.0;
  for (std::size_t k = len; k >= 1; --k) {
    const Seg& s = segs_[segs_.size() - k];
    sol.sums.merge(s.sums);
    duration += s.duration;
    if (k == len) sol.first_seg = s.id;
    if (k == 1) sol.last_seg = s.id;
  }
  sol.sums.centre();
  const HarmonicSums& h = sol.sums;
  sol.ref_g = h.ref_g;
  sol.ref_a = h.ref_a;
  sol.period = duration * two_pi / std::abs(angle);
  sol.angle = angle;
  if (method_ == BiasMethod::mean) {
    sol.acc_b3 = Eigen::Vector2d(h.m_ax(0), h.m_ay(0)) / h.n;  // Eq. 12
    sol.gyr_b3 = Eigen::Vector2d(h.m_gx(0), h.m_gy(0)) / h.n;
    sol.acc_z_b3 = h.m_az(0) / h.n;
    // q is centred: its mean (γ) is 0.
  } else {
    // Item 5, each axis on its own: the 4-parameter fit for c, the 3-parameter
    // intercepts for the bias (see BiasSolution).
    const Eigen::Vector4d ax = fit_axis(h.gram_a, h.m_ax);
    const Eigen::Vector4d ay = fit_axis(h.gram_a, h.m_ay);
    const Eigen::Vector4d gx = fit_axis(h.gram_g, h.m_gx);
    const Eigen::Vector4d gy = fit_axis(h.gram_g, h.m_gy);
    sol.acc_c_axis = Eigen::Vector2d(ax(3), ay(3));
    sol.gyr_c_axis = Eigen::Vector2d(gx(3), gy(3));
    sol.acc_b3 = Eigen::Vector2d(intercept3(h.gram_a, h.m_ax.head<3>()), intercept3(h.gram_a, h.m_ay.head<3>()));
    sol.gyr_b3 = Eigen::Vector2d(intercept3(h.gram_g, h.m_gx.head<3>()), intercept3(h.gram_g, h.m_gy.head<3>()));
    sol.acc_z_b3 = intercept3(h.gram_a, h.m_az.head<3>());
    sol.gamma_a = intercept3(h.gram_a, h.gram_a.block<3, 1>(0, 3));
    sol.gamma_g = intercept3(h.gram_g, h.gram_g.block<3, 1>(0, 3));
  }
  sol.valid = true;
  return sol;
}

}  // namespace rimu
