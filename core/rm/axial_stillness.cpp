#include "core/rm/axial_stillness.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rimu {

AxialStillness::AxialStillness(double noise_density, int magnets)
    : noise_density_(noise_density), magnets_(magnets > 0 ? magnets : 1) {}

double AxialStillness::Revolution::seconds() const { return std::accumulate(duration.begin(), duration.begin() + n, 0.0); }

double AxialStillness::Revolution::rate() const {
  return std::accumulate(integral.begin(), integral.begin() + n, 0.0) / seconds();
}

bool AxialStillness::agree(const Revolution& a, const Revolution& b) const {
  auto within = [&](double ra, double da, double rb, double db) {
    return std::abs(ra - rb) <= 4.0 * noise_density_ * std::sqrt(1.0 / da + 1.0 / db);
  };
  if (!within(a.rate(), a.seconds(), b.rate(), b.seconds())) return false;
  for (int k = 0; k < a.n && k < b.n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!within(a.integral[i] / a.duration[i], a.duration[i], b.integral[i] / b.duration[i], b.duration[i]))
      return false;
  }
  return true;
}

void AxialStillness::interrupt() {
  now_ = Revolution{};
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
  const auto k = static_cast<std::size_t>(std::min(now_.n, max_segments - 1));
  now_.integral[k] += integral;
  now_.duration[k] += d;
  now_.n = static_cast<int>(k) + 1;
  if (now_.n < std::min(magnets_, max_segments)) return std::nullopt;
  std::optional<Block> confirmed;
  if (previous_) {
    if (agree(*previous_, now_)) {
      // The first agreement of a run hands on the reference as well: one block of both.
      const bool both = !previous_used_;
      const double sum = now_.rate() * now_.seconds() + (both ? previous_->rate() * previous_->seconds() : 0.0);
      const double seconds = now_.seconds() + (both ? previous_->seconds() : 0.0);
      confirmed = Block{sum / seconds, seconds, t1};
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
