#pragma once
// Unit constants and conversions, defined once for every layer: angles (rad ↔ deg, a turn),
// rates (rad/s ↔ deg/h), gravity-based accelerations (g, mg, µg) and the Earth's rate.
// Multiply a value in the unit on the left of `_to_` by the factor to get the unit on the right.
#include <numbers>

namespace rimu {

inline constexpr double two_pi = 2.0 * std::numbers::pi;  ///< one turn [rad]
inline constexpr double deg_to_rad = std::numbers::pi / 180.0;
inline constexpr double rad_to_deg = 180.0 / std::numbers::pi;
inline constexpr double rad_s_to_deg_h = rad_to_deg * 3600.0;  ///< rad/s → °/h

/// Standard gravity [m/s²]: the unit of "g", "mg" and "µg" (not the local gravity).
inline constexpr double standard_gravity = 9.80665;
inline constexpr double m_s2_to_mg = 1000.0 / standard_gravity;
/// One µg [m/s²]. Written out: standard_gravity·1e-6 rounds to a neighbouring double.
inline constexpr double micro_g = 9.80665e-6;
static_assert(micro_g - standard_gravity * 1e-6 < 1e-20 && standard_gravity * 1e-6 - micro_g < 1e-20);

/// The Earth's rotation rate ω_ie [rad/s] (WGS-84).
inline constexpr double earth_rate = 7.292115e-5;

/// Conversions of a value read from or written to a file (config, plot data): x·π/180 and
/// x·180/π, rounded twice — the form those values have always been converted with, kept so
/// that they stay bit-identical (a product with deg_to_rad differs from it in the last bit
/// for some values, e.g. 3° and 1.5°).
constexpr double rad_from_deg(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double deg_from_rad(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace rimu
