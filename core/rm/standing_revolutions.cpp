#include "core/rm/standing_revolutions.hpp"

#include <cmath>

namespace rimu {

void StandingRevolutions::Block::add(const Block& b) {
  integral += b.integral;
  duration += b.duration;
  segments += b.segments;
}

std::optional<StandingRevolutions::Block> StandingRevolutions::add(const Eigen::Vector3d& mean, double duration) {
  if (!mean.allFinite() || !(duration > 0.0)) {
    interrupt();
    return std::nullopt;
  }
  now_.integral += mean * duration;
  now_.duration += duration;
  if (++now_.segments < segments_) return std::nullopt;
  const Block done = now_;
  now_ = Block{};
  if (closed_) return std::nullopt;
  if (reference_ && !agree(*reference_, done)) {
    ++disagreed_;
    closed_ = true;
    return std::nullopt;
  }
  if (!previous_ || !agree(*previous_, done)) {
    if (previous_) ++disagreed_;
    previous_ = done;
    previous_used_ = false;
    return std::nullopt;
  }
  if (!reference_) reference_ = *previous_;
  if (!previous_used_) pending_.add(*previous_);
  pending_.add(done);
  previous_ = done;
  previous_used_ = true;
  if (pending_.duration < hold_s) return std::nullopt;
  const Block block = pending_;
  pending_ = Block{};
  return block;
}

void StandingRevolutions::interrupt() {
  now_ = Block{};
  previous_.reset();
  previous_used_ = false;
}

void StandingRevolutions::end_standstill() {
  interrupt();
  reference_.reset();
  pending_ = Block{};
  closed_ = false;
}

bool StandingRevolutions::agree(const Block& a, const Block& b) const {
  const double tolerance = 6.0 * noise_density_ * std::sqrt(1.0 / a.duration + 1.0 / b.duration);
  return ((a.mean() - b.mean()).cwiseAbs().array() <= tolerance).all();
}

}  // namespace rimu
