#include "core/sim/reed_switch.hpp"

#include <limits>

namespace rimu::sim {

ReedSwitch::ReedSwitch(const ReedOptions& options, std::uint64_t seed)
    : options_(options),
      train_(EdgeTrain::Bounce{options.bounce_s, options.bounce_probability, options.bounce_max_pairs},
             Rng(seed, RngStream::reed_bounce)),
      miss_rng_(seed, RngStream::reed_miss),
      spurious_rng_(seed, RngStream::reed_spurious) {}

void ReedSwitch::start(double t, int magnet) {
  magnet_ = magnet;
  magnet_closed_ = magnet >= 0;
  train_.start(t, magnet_closed_, options_.initial_edge);
  next_spurious_ = options_.spurious_rate_hz > 0.0 ? t + spurious_rng_.exponential(options_.spurious_rate_hz)
                                                   : std::numeric_limits<double>::infinity();
}

void ReedSwitch::update(double t, EdgeKind kind, int magnet) {
  train_.set(t, magnet_closed_ || spurious_active_, kind, magnet);
}

bool ReedSwitch::enter(double t, int magnet) {
  run_until(t);
  magnet_ = magnet;
  magnet_closed_ = !miss_rng_.bernoulli(options_.miss_probability);
  update(t, EdgeKind::closure, magnet);
  return magnet_closed_;
}

void ReedSwitch::leave(double t) {
  run_until(t);
  magnet_closed_ = false;
  update(t, EdgeKind::closure, magnet_);
  magnet_ = -1;
}

void ReedSwitch::run_until(double t) {
  while (next_spurious_ < t) {
    const double now = next_spurious_;
    if (!spurious_active_) {
      spurious_active_ = true;
      SimClosure c;
      c.spurious = true;
      c.t_close = now;
      spurious_open_ = c;
      next_spurious_ = now + options_.spurious_duration_s;
    } else {
      spurious_active_ = false;
      spurious_open_->t_open = now;
      spurious_done_.push_back(*spurious_open_);
      spurious_open_.reset();
      next_spurious_ = now + spurious_rng_.exponential(options_.spurious_rate_hz);
    }
    update(now, EdgeKind::spurious, -1);
  }
}

void ReedSwitch::take_spurious(std::vector<SimClosure>& out) {
  out.insert(out.end(), spurious_done_.begin(), spurious_done_.end());
  spurious_done_.clear();
}

void ReedSwitch::finish(double t_end) {
  run_until(t_end);
  if (spurious_open_) {
    spurious_open_->partial = true;
    spurious_done_.push_back(*spurious_open_);
    spurious_open_.reset();
  }
}

}  // namespace rimu::sim
