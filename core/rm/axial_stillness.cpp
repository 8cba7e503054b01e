#include "core/rm/axial_stillness.hpp"

#include <cmath>
#include <numeric>

namespace rimu {

AxialStillness::AxialStillness(double noise_density, int magnets)
    : noise_density_(noise_density), magnets_(magnets > 0 ? magnets : 1) {}

double AxialStillness::Revolution::seconds() const { return std::accumulate(duration.begin(), duration.end(), 0.0); }

double AxialStillness::Revolution::rate() const {
  return std::accumulate(integral.begin(), integral.end(), 0.0) / seconds();
}

bool AxialStillness::agree(const Revolution& a, const Revolution& b) const {
  auto within = [&](double ra, double da, double rb, double db) {
    return std::abs(ra - rb) <= 4.0 * noise_density_ * std::sqrt(1.0 / da + 1.0 / db);
  };
  if (!within(a.rate(), a.seconds(), b.rate(), b.seconds())) return false;
  for (std::size_t k = 0; k < a.integral.size(); ++k) {
    if (!within(a.integral[k] / a.duration[k], a.duration[k], b.integral[k] / b.duration[k], b.duration[k]))
      return false;
  }
  return true;
}

void AxialStillness::interrupt() {
  now_.integral.clear();
  now_.duration.clear();
  open_ = false;
  previous_.reset();
  previous_used_ = false;
}

std::optional<AxialStillness::Block> AxialStillness::add(double integral, double t0, double t1) {
  const double d = t1 - t0;
  if (!std::isfinite(integral) || !(d > 0.0)) {
    interrupt();
    return std::nullopt;
  }
  // Segments follow each other without a gap, or the revolution starts again.
  if (open_ && std::abs(t0 - t_last_) > 1e-6 * (1.0 + std::abs(t0))) interrupt();
  open_ = true;
  t_last_ = t1;
  now_.integral.push_back(integral);
  now_.duration.push_back(d);
  if (static_cast<int>(now_.integral.size()) < magnets_) return std::nullopt;
  std::optional<Block> confirmed;
  if (previous_) {
    if (agree(*previous_, now_)) {
      // The first agreement of a run hands on the reference as well: one block of both.
      const double i = now_.rate() * now_.seconds() + (previous_used_ ? 0.0 : previous_->rate() * previous_->seconds());
      const double d = now_.seconds() + (previous_used_ ? 0.0 : previous_->seconds());
      confirmed = Block{i / d, d, t1};
    } else {
      ++refused_;
    }
  }
  previous_used_ = confirmed.has_value();
  previous_ = std::move(now_);
  now_ = Revolution{};
  return confirmed;
}

}  // namespace rimu
