#include "core/rm/harmonic_sums.hpp"

#include <cmath>

namespace rimu {

void HarmonicSums::add(double theta, double w, const Eigen::Vector3d& acc,
                       const Eigen::Vector2d& gyr_xy) {
  add_cs(std::cos(theta), std::sin(theta), w, acc, gyr_xy);
}

void HarmonicSums::add_cs(double c, double s, double w, const Eigen::Vector3d& acc,
                          const Eigen::Vector2d& gyr_xy) {
  if (n == 0.0) {
    ref_g = w;
    ref_a = w * w;
  }
  const Eigen::Vector4d pg(1.0, c, s, w - ref_g);
  const Eigen::Vector4d pa(1.0, c, s, w * w - ref_a);
  n += 1.0;
  gram_g.noalias() += pg * pg.transpose();
  gram_a.noalias() += pa * pa.transpose();
  m_gx += gyr_xy.x() * pg;
  m_gy += gyr_xy.y() * pg;
  m_ax += acc.x() * pa;
  m_ay += acc.y() * pa;
  m_az += acc.z() * pa;
}

namespace {
// q' = q − d  ⇒  φ' = T φ with T = I − d·e3·e0ᵀ: the Gram matrix becomes T·G·Tᵀ, each
// moment vector T·m.
Eigen::Matrix4d shift_map(double d) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(3, 0) = -d;
  return T;
}
}  // namespace

void HarmonicSums::shift_to(double new_ref_g, double new_ref_a) {
  if (const double d = new_ref_g - ref_g; d != 0.0) {
    const Eigen::Matrix4d T = shift_map(d);
    gram_g = T * gram_g * T.transpose();
    m_gx = T * m_gx;
    m_gy = T * m_gy;
  }
  if (const double d = new_ref_a - ref_a; d != 0.0) {
    const Eigen::Matrix4d T = shift_map(d);
    gram_a = T * gram_a * T.transpose();
    m_ax = T * m_ax;
    m_ay = T * m_ay;
    m_az = T * m_az;
  }
  ref_g = new_ref_g;
  ref_a = new_ref_a;
}

void HarmonicSums::merge(const HarmonicSums& other) {
  if (other.n == 0.0) return;
  if (n == 0.0) {
    *this = other;
    return;
  }
  HarmonicSums o = other;
  o.shift_to(ref_g, ref_a);
  n += o.n;
  gram_g += o.gram_g;
  gram_a += o.gram_a;
  m_gx += o.m_gx;
  m_gy += o.m_gy;
  m_ax += o.m_ax;
  m_ay += o.m_ay;
  m_az += o.m_az;
}

void HarmonicSums::centre() { shift_to(mean_g(), mean_a()); }

}  // namespace rimu
