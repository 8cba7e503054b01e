#include "core/rm/magnet_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "core/floor_div.hpp"
#include "core/units.hpp"

namespace rimu {

MagnetCalibration::MagnetCalibration(int magnets, bool enabled)
    : m_(magnets < 1 ? 1 : (magnets > kMax ? kMax : magnets)), enabled_(enabled) {}

double MagnetCalibration::angle(int k) const {
  k = ((k % m_) + m_) % m_;
  if (k == 0) return 0.0;
  const double spacing = two_pi / m_;
  const double nominal = k * spacing;
  if (!enabled_ || count_[static_cast<std::size_t>(k)] == 0) return nominal;
  // A mean of angles within a quarter spacing of nominal (on_control_point, and load's
  // validated file): the clamp, and the steps toward nominal, take off only the rounding of
  // sum/count and of nominal ± quarter, with InstallationCalibration::validate's arithmetic.
  const double quarter = 0.25 * spacing;
  double a = std::clamp(sum_[static_cast<std::size_t>(k)] / count_[static_cast<std::size_t>(k)], nominal - quarter,
                        nominal + quarter);
  while (std::abs(a - nominal) > quarter) a = std::nextafter(a, nominal);
  return a;
}

MagnetCalibration::Angles MagnetCalibration::angles() const {
  Angles a{};
  for (int k = 0; k < m_; ++k) a[static_cast<std::size_t>(k)] = angle(k);
  return a;
}

double MagnetCalibration::position(std::int64_t p) const {
  const std::int64_t turns = floor_div(p, m_);
  const int k = static_cast<int>(p - turns * m_);
  return angle(k) + two_pi * static_cast<double>(turns);
}

void MagnetCalibration::add_revolution() {
  const Angles before = angles();
  for (int i = 0; i < n_pts_; ++i) {
    const std::size_t k = static_cast<std::size_t>(pts_p_[static_cast<std::size_t>(i)]);
    sum_[k] += pts_a_[static_cast<std::size_t>(i)];
    ++count_[k];
  }
  ++revs_;
  moved_ = 0.0;
  for (int k = 0; k < m_; ++k) moved_ = std::max(moved_, std::abs(angle(k) - before[static_cast<std::size_t>(k)]));
}

bool MagnetCalibration::on_control_point(std::int64_t p, double a, bool segment_ok) {
  if (!enabled_) return false;
  if (!segment_ok) open_ = false;
  const bool at_index = floor_div(p, m_) * m_ == p;
  if (!open_) {
    if (at_index) {
      open_ = true;
      p0_ = p;
      a0_ = a;
      n_pts_ = 0;
    }
    return false;
  }
  const std::int64_t d = p - p0_;
  if (d == m_ || d == -m_) {
    const double g_rev = a - a0_;  // signed gyro angle of the revolution
    const double dir = d > 0 ? 1.0 : -1.0;
    // Each point's angle in [0, 2π) and its magnet; a revolution where one lies more than a
    // quarter spacing from its nominal place counted its closures wrongly and is left out
    // whole (the mean then stays where InstallationCalibration::validate accepts it).
    const double quarter = 0.25 * two_pi / m_;
    bool sane = std::abs(g_rev) > 0.0;
    for (int i = 0; i < n_pts_ && sane; ++i) {
      const std::size_t iu = static_cast<std::size_t>(i);
      const double frac = (pts_a_[iu] - a0_) / g_rev;  // (0, 1)
      double ang = std::fmod(dir * two_pi * frac, two_pi);
      if (ang < 0) ang += two_pi;
      pts_a_[iu] = ang;
      pts_p_[iu] -= floor_div(pts_p_[iu], m_) * m_;
      sane = std::abs(ang - two_pi * static_cast<double>(pts_p_[iu]) / m_) <= quarter;
    }
    if (sane) add_revolution();
    p0_ = p;  // this control point opens the next revolution
    a0_ = a;
    n_pts_ = 0;
    return sane;
  }
  // Inside the revolution (same direction by construction: a direction change breaks the segment).
  if ((d > 0 && d < m_) || (d < 0 && d > -m_)) {
    if (n_pts_ < static_cast<int>(pts_p_.size())) {
      pts_p_[static_cast<std::size_t>(n_pts_)] = p;
      pts_a_[static_cast<std::size_t>(n_pts_)] = a;
      ++n_pts_;
    }
    return false;
  }
  // Jumped past the revolution's end (its closing magnet-0 closure was missed): restart.
  open_ = at_index;
  p0_ = p;
  a0_ = a;
  n_pts_ = 0;
  return false;
}

}  // namespace rimu

namespace rimu {

void MagnetCalibration::load(const double* angles, int revs) {
  if (!enabled_ || revs <= 0) return;
  const int w = revs > 16 ? 16 : revs;
  for (int k = 1; k < m_; ++k) {
    sum_[static_cast<std::size_t>(k)] = angles[k] * w;
    count_[static_cast<std::size_t>(k)] = w;
  }
  revs_ = revs;
}

}  // namespace rimu
