#include "core/sim/edge_train.hpp"

#include <algorithm>

namespace rimu::sim {

EdgeTrain::EdgeTrain(const Bounce& bounce, Rng rng) : bounce_(bounce), rng_(rng) {}

void EdgeTrain::start(double t, bool level, bool report) {
  emitted_level_ = level;
  if (report && level) pending_.push_back(SimEdge{0, t, level, EdgeKind::initial, -1});
}

bool EdgeTrain::level() const { return pending_.empty() ? emitted_level_ : pending_.back().closed; }

void EdgeTrain::set(double t, bool level, EdgeKind kind, int magnet) {
  while (!pending_.empty() && pending_.back().kind == EdgeKind::bounce && pending_.back().t_sim >= t) {
    pending_.pop_back();
  }
  if (this->level() == level) return;
  pending_.push_back(SimEdge{0, t, level, kind, magnet});
  if (bounce_.time_s <= 0.0 || !rng_.bernoulli(bounce_.probability)) return;
  const auto pairs = 1 + rng_.below(static_cast<std::uint64_t>(bounce_.max_pairs));
  scratch_.clear();
  for (std::uint64_t i = 0; i < 2 * pairs; ++i) scratch_.push_back(t + bounce_.time_s * rng_.uniform());
  std::sort(scratch_.begin(), scratch_.end());
  bool l = level;
  for (double tb : scratch_) {
    if (tb <= t) continue;  // uniform() may return 0; keep strictly after the edge
    l = !l;
    pending_.push_back(SimEdge{0, tb, l, EdgeKind::bounce, magnet});
  }
  if (l != level) pending_.pop_back();  // a dropped time left the burst uneven: end at the level
}

void EdgeTrain::take(double t_end, std::vector<SimEdge>& out) {
  while (!pending_.empty() && pending_.front().t_sim < t_end) {
    SimEdge e = pending_.front();
    pending_.pop_front();
    e.index = emitted_++;
    emitted_level_ = e.closed;
    out.push_back(e);
  }
}

}  // namespace rimu::sim
