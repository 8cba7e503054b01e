#include "core/rm/reed_debouncer.hpp"

namespace rimu {

void ReedDebouncer::enqueue(const Closure& c) {
  if (!queue_.try_push_back(c)) ++dropped_;  // cannot happen with sane input; count, never crash
}

void ReedDebouncer::finish_pending() {
  if (state_ == State::opening) enqueue(cur_);
  state_ = State::open;
}

void ReedDebouncer::push(const ReedEdge& e, double t) {
  if (e.lost_before > 0) {
    lost_ += e.lost_before;
    // Edges of the current closure are missing: its centre is unknown.
    if (state_ != State::open) cur_.intact = false;
  }
  if (e.closed) {
    switch (state_) {
      case State::opening:
        if (t - cur_.t_open < debounce_s_) {  // bounce: re-joins the closure
          debounced_ += 2;
          state_ = State::closed;
          return;
        }
        finish_pending();
        break;
      case State::closed:  // two closing edges: the opening edge was lost
        cur_.intact = false;
        cur_.t_open = t;
        enqueue(cur_);
        break;
      case State::open: break;
    }
    cur_ = Closure{t, t, e.lost_before == 0};
    state_ = State::closed;
  } else {
    switch (state_) {
      case State::closed:
      case State::opening:  // a second opening edge in the bounce window moves the end
        if (state_ == State::opening) ++debounced_;
        cur_.t_open = t;
        state_ = State::opening;
        break;
      case State::open:
        // Opening without closing: the closure began before we listened (e.g. resting on
        // a magnet at start) or its closing edge was lost. Not a control point.
        break;
    }
  }
}

std::optional<Closure> ReedDebouncer::poll(double t) {
  if (state_ == State::opening && t - cur_.t_open >= debounce_s_) finish_pending();
  if (queue_.empty()) return std::nullopt;
  const Closure c = queue_.front();
  queue_.pop_front();
  return c;
}

void ReedDebouncer::flush() { finish_pending(); }

}  // namespace rimu
