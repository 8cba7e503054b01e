#pragma once
// The reed switch's contact: closed while the platform is inside a magnet's window, except for
// missed closures (a window passes and the contact stays open, probability p), plus spurious
// closures (a Poisson process counted while none is active, each of a fixed length) and contact
// bounce (edge_train.hpp). The contact's level is (magnet closure ∨ spurious closure).
// The windows themselves (geometry) are MagnetRing's job.
#include <optional>
#include <vector>

#include "core/sim/edge_train.hpp"
#include "core/sim/rng.hpp"
#include "core/sim/sim_options.hpp"
#include "core/sim/sim_types.hpp"

namespace rimu::sim {

class ReedSwitch {
 public:
  ReedSwitch(const ReedOptions& options, std::uint64_t seed);

  /// The stream starts at t, inside magnet `magnet`'s window (−1: none).
  void start(double t, int magnet);
  /// The platform enters magnet k's window at t (moving). False: this closure is missed.
  bool enter(double t, int magnet);
  /// The platform leaves the current window at t.
  void leave(double t);
  /// Runs the spurious closures that begin or end before t.
  void run_until(double t);

  /// Edges before t_end, in time order.
  void take_edges(double t_end, std::vector<SimEdge>& out) { train_.take(t_end, out); }
  /// Spurious closures that ended (and at the end of the stream, `finish`, the open one).
  void take_spurious(std::vector<SimClosure>& out);
  void finish(double t_end);

 private:
  void update(double t, EdgeKind kind, int magnet);

  ReedOptions options_;
  EdgeTrain train_;
  Rng miss_rng_;
  Rng spurious_rng_;
  bool magnet_closed_ = false;  ///< the contact is held by a magnet
  int magnet_ = -1;
  bool spurious_active_ = false;
  double next_spurious_ = 0.0;  ///< start of the next spurious closure (or end of the active one)
  std::optional<SimClosure> spurious_open_;
  std::vector<SimClosure> spurious_done_;
};

}  // namespace rimu::sim
