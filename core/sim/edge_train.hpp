#pragma once
// The reed contact's edge sequence: level changes in time order, each optionally followed by a
// burst of contact bounce (1…max extra open/close pairs within the bounce time, ending at the
// new level). A change that arrives inside a pending burst cuts the burst; levels always
// alternate.
#include <deque>
#include <vector>

#include "core/sim/rng.hpp"
#include "core/sim/sim_types.hpp"

namespace rimu::sim {

class EdgeTrain {
 public:
  struct Bounce {
    double time_s = 0.0;  ///< burst length (0: no bounce)
    double probability = 1.0;
    int max_pairs = 3;
  };

  EdgeTrain(const Bounce& bounce, Rng rng);

  /// The level at the start; `report` emits a closed level as an `initial` edge at t (an
  /// open switch is the resting state and gives no edge).
  void start(double t, bool level, bool report);
  /// The contact's level becomes `level` at t (t not before earlier calls).
  void set(double t, bool level, EdgeKind kind, int magnet);
  /// Moves the edges before t_end to `out`, numbering them.
  void take(double t_end, std::vector<SimEdge>& out);
  /// The level after every edge so far (pending bounce included).
  bool level() const;

 private:
  Bounce bounce_;
  Rng rng_;
  std::deque<SimEdge> pending_;
  bool emitted_level_ = false;
  std::uint64_t emitted_ = 0;
  std::vector<double> scratch_;
};

}  // namespace rimu::sim
