#include "core/rm/installation.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

std::optional<std::string> InstallationCalibration::validate(int expected_magnets) const {
  if (magnets != expected_magnets)
    return "magnets: the file is for " + std::to_string(magnets) + " magnets, the config has " +
           std::to_string(expected_magnets);
  if (magnets < 2 || magnets > max_magnets) return "magnets: must be 2..16";
  if (magnet_revs < 0 || axial_scale_revs < 0 || coupling_revs < 0) return "revolutions: must be ≥ 0";
  if (magnet_revs > 0) {
    // Each magnet within a quarter spacing of its nominal place, in order.
    const double spacing = two_pi / magnets;
    for (int k = 0; k < magnets; ++k) {
      const double a = magnet_angles[static_cast<std::size_t>(k)];
      if (!std::isfinite(a) || std::abs(a - k * spacing) > 0.25 * spacing)
        return "magnet_angles/" + std::to_string(k) + ": not within a quarter spacing of " +
               std::to_string(k * 360.0 / magnets) + "°";
    }
  }
  if (axial_scale_revs > 0 && !(std::isfinite(axial_scale) && std::abs(axial_scale) < max_axial_scale))
    return "axial_scale: must be within ±5 %";
  if (coupling_revs > 0 && !(gyr_coupling.allFinite() && gyr_coupling.norm() < max_gyr_coupling))
    return "gyr_coupling: must be below 0.1 (5.7°)";
  return std::nullopt;
}

}  // namespace rimu
