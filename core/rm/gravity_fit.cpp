#include "core/rm/gravity_fit.hpp"

#include <cmath>

#include "core/earth_model.hpp"
#include "core/units.hpp"

namespace rimu {

double site_gravity(const RmOptions& o) {
  return o.latitude_deg ? earth::normal_gravity(*o.latitude_deg * deg_to_rad, o.height_m) : 0.0;
}

const char* to_string(GravityFitState s) {
  switch (s) {
    case GravityFitState::no_site: return "no_site";
    case GravityFitState::unobservable: return "unobservable";
    case GravityFitState::learning: return "learning";
    case GravityFitState::estimated: return "estimated";
    case GravityFitState::held: return "held";
  }
  return "no_site";
}

std::optional<double> GatedResidual::take(double limit) {
  if (sum_.d < min_standing_s) return std::nullopt;
  const double change = sum_.mean();
  if (!std::isfinite(change) || std::abs(change) > limit) {
    ++rejected_;
    sum_.reset();
    return std::nullopt;
  }
  sum_.rebase(change);
  return change;
}

}  // namespace rimu
