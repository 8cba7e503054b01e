#include "core/rm/coupling_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <cmath>

namespace rimu {

CouplingEstimator::CouplingEstimator(int revs) : lambda_(std::exp(-1.0 / (revs < 1 ? 1 : revs))) {}

void CouplingEstimator::reset() {
  info_.setZero();
  h_.setZero();
  c_.setZero();
  valid_ = false;
}

bool CouplingEstimator::solve_window(const HarmonicSums& s, Eigen::Matrix<double, 6, 1>& x,
                                     Eigen::Matrix2d& info) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  // Each unknown's regressor in the x row and the y row, as (index into φ = [1,c,s,q], sign);
  // index −1: absent. Unknowns: b_x, b_y, c_x, c_y, v_x, v_y.
  struct Term { int idx; double sign; };
  static constexpr std::array<Term, 6> xr{{{0, 1.0}, {-1, 0.0}, {3, 1.0}, {-1, 0.0}, {1, 1.0}, {2, 1.0}}};
  static constexpr std::array<Term, 6> yr{{{-1, 0.0}, {0, 1.0}, {-1, 0.0}, {3, 1.0}, {2, -1.0}, {1, 1.0}}};
  Mat6 N = Mat6::Zero();
  Vec6 h = Vec6::Zero();
  for (std::size_t i = 0; i < 6; ++i) {
    if (xr[i].idx >= 0) h(static_cast<Eigen::Index>(i)) += xr[i].sign * s.m_gx(xr[i].idx);
    if (yr[i].idx >= 0) h(static_cast<Eigen::Index>(i)) += yr[i].sign * s.m_gy(yr[i].idx);
    for (std::size_t j = 0; j < 6; ++j) {
      double v = 0.0;
      if (xr[i].idx >= 0 && xr[j].idx >= 0) v += xr[i].sign * xr[j].sign * s.gram_g(xr[i].idx, xr[j].idx);
      if (yr[i].idx >= 0 && yr[j].idx >= 0) v += yr[i].sign * yr[j].sign * s.gram_g(yr[i].idx, yr[j].idx);
      N(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
    }
  }
  // No spread of q (steady rate): c is not observable.
  if (s.n <= 0.0 || s.gram_g(3, 3) <= 1e-10 * s.n) return false;
  const Eigen::LDLT<Mat6> ldlt(N);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  x = ldlt.solve(h);
  // Information on (c_x, c_y): the Schur complement of the other unknowns.
  static constexpr std::array<int, 4> o{0, 1, 4, 5};
  Eigen::Matrix4d Noo;
  Eigen::Matrix<double, 4, 2> Noc;
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) Noo(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = N(o[i], o[j]);
    Noc(static_cast<Eigen::Index>(i), 0) = N(o[i], 2);
    Noc(static_cast<Eigen::Index>(i), 1) = N(o[i], 3);
  }
  const Eigen::LDLT<Eigen::Matrix4d> l4(Noo);
  info = N.block<2, 2>(2, 2) - Noc.transpose() * l4.solve(Noc);
  return x.allFinite() && info.allFinite() && info.trace() > 1e-10 * s.n;
}

bool CouplingEstimator::add_window(const HarmonicSums& centred) {
  Eigen::Matrix<double, 6, 1> x;
  Eigen::Matrix2d info;
  if (!solve_window(centred, x, info)) return false;
  info_ = lambda_ * info_ + info;
  h_ = lambda_ * h_ + info * x.segment<2>(2);
  const Eigen::FullPivLU<Eigen::Matrix2d> lu(info_);
  if (!lu.isInvertible()) return false;
  c_ = lu.solve(h_);
  valid_ = c_.allFinite();
  if (!valid_) c_.setZero();
  return valid_;
}

}  // namespace rimu
