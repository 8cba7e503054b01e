#pragma once
// Reed-switch edges → debounced closures (METHOD.md item 1). The engine finds a closure's
// centre from the gyro angle at its two edges (rm_engine.cpp, handle_closure).
#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/fixed_ring.hpp"
#include "core/reed_edge.hpp"

namespace rimu {

/// One debounced closure of the reed switch.
struct Closure {
  double t_close = 0.0;  ///< first closing edge
  double t_open = 0.0;   ///< last opening edge
  bool intact = true;    ///< false: an edge of it was lost or duplicated (centre unknown)
};

/// Merges contact bounce and turns edges into closures.
///
/// An edge within `debounce_s` of the previous edge is bounce: a closing edge that follows
/// an opening edge that soon re-joins the closure, so a closure runs from its first
/// closing edge to an opening edge after which the switch stayed open for `debounce_s`.
/// A closure is therefore final only `debounce_s` after its last opening edge: finished
/// closures wait in a small queue until `poll` releases them.
class ReedDebouncer {
 public:
  explicit ReedDebouncer(double debounce_s) : debounce_s_(debounce_s) {}

  /// `t`: the edge's time in the engine's seconds (RmEngine: since its epoch), not e.t_ns.
  void push(const ReedEdge& e, double t);
  /// Releases the next closure that is final at time t (one per call).
  std::optional<Closure> poll(double t);
  /// End of input: the pending closure is final whatever comes next.
  void flush();

  bool closed() const { return state_ == State::closed; }
  std::uint64_t debounced() const { return debounced_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t dropped() const { return dropped_; }  ///< queue overflow

 private:
  enum class State { open, closed, opening };  // opening: opened, bounce window running
  void finish_pending();
  void enqueue(const Closure& c);

  double debounce_s_;
  State state_ = State::open;
  Closure cur_;
  FixedRing<Closure, 8> queue_;
  std::uint64_t debounced_ = 0, lost_ = 0, dropped_ = 0;
};

}  // namespace rimu
