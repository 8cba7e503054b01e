#include "core/rm/installation.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

Expected<void> InstallationCalibration::validate(int expected_magnets) const {
  if (magnets != expected_magnets)
    return Error::at(&magnets, "/magnets", "the file is for " + std::to_string(magnets) + " magnets, the config has " +
                          std::to_string(expected_magnets));
  if (magnets < 2 || magnets > max_magnets) return Error::at(&magnets, "/magnets", "must be 2..16");
  if (magnet_revs < 0) return Error::at(&magnet_revs, "/revolutions", "must be ≥ 0");
  if (axial_scale_revs < 0) return Error::at(&axial_scale_revs, "/revolutions", "must be ≥ 0");
  if (coupling_revs < 0) return Error::at(&coupling_revs, "/revolutions", "must be ≥ 0");
  if (profile_revs < 0) return Error::at(&profile_revs, "/profile_revs", "must be ≥ 0");
  if (magnet_revs > 0) {
    // Each magnet within a quarter spacing of its nominal place, in order.
    const double spacing = two_pi / magnets;
    for (int k = 0; k < magnets; ++k) {
      const double a = magnet_angles[static_cast<std::size_t>(k)];
      if (!std::isfinite(a) || std::abs(a - k * spacing) > 0.25 * spacing)
        return Error::at(&magnet_angles[static_cast<std::size_t>(k)], "/magnet_angles/" + std::to_string(k),
                         "not within a quarter spacing of " + std::to_string(k * 360.0 / magnets) + "°");
    }
  }
  if (axial_scale_revs > 0 && !(std::isfinite(axial_scale) && std::abs(axial_scale) < max_axial_scale))
    return Error::at(&axial_scale, "/axial_scale", "must be within ±5 %");
  if (coupling_revs > 0 && !(gyr_coupling.allFinite() && gyr_coupling.norm() < max_gyr_coupling))
    return Error::at(&gyr_coupling, "/gyr_coupling", "must be below 0.1 (5.7°)");
  if (!(axial_acc_s >= 0.0)) return Error::at(&axial_acc_s, "/axial_acc_s", "must be ≥ 0");
  if (axial_acc_s > 0.0 && !(std::isfinite(axial_acc) && std::abs(axial_acc) <= max_axial_acc))
    return Error::at(&axial_acc, "/axial_acc", "must be within ±0.5 m/s² (51 mg)");
  if (!(in_plane_scale_s >= 0.0)) return Error::at(&in_plane_scale_s, "/in_plane_scale_s", "must be ≥ 0");
  if (in_plane_scale_s > 0.0 && !(std::isfinite(in_plane_scale) && std::abs(in_plane_scale) <= max_in_plane_scale))
    return Error::at(&in_plane_scale, "/in_plane_scale", "must be within ±0.01 (1 %)");
  if (!(g_sensitivity_s.minCoeff() >= 0.0) || !g_sensitivity_s.allFinite())
    return Error::at(&g_sensitivity_s, "/g_sensitivity_s", "must be ≥ 0");
  if (g_sensitivity_s.maxCoeff() > 0.0 &&
      !(g_sensitivity.allFinite() && g_sensitivity.cwiseAbs().maxCoeff() <= max_g_sensitivity))
    return Error::at(&g_sensitivity, "/g_sensitivity", "must be within ±0.05 °/s/g");
  if (profile_revs > 0) {
    double sum = 0.0;
    for (double c : rate_profile) sum += std::abs(c);
    if (!std::isfinite(sum) || sum > max_profile_sum)
      return Error::at(&rate_profile, "/rate_profile", "the ripple's terms must add up to at most 0.5 (a rate within ±50 % of its mean)");
  }
  return {};
}

}  // namespace rimu
