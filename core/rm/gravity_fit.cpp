#include "core/rm/gravity_fit.hpp"

#include <cmath>

namespace rimu {

const char* to_string(GravityFitState s) {
  switch (s) {
    case GravityFitState::no_site: return "no_site";
    case GravityFitState::unobservable: return "unobservable";
    case GravityFitState::learning: return "learning";
    case GravityFitState::estimated: return "estimated";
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
