#pragma once
// Standing segments gathered into whole revolutions for the axial-bias filter, each handed on
// only when it agrees with the one before it.
#include <array>
#include <optional>

namespace rimu {

/// The motion detector watches the in-plane gyros and the accelerometers; a slow, smooth
/// motion about the axis alone (a longitudinal axis on a road that rolls the car while it
/// cruises: ±0.5 °/s, measured) can pass for standing, and the axial-bias filter would take
/// it for bias (58 °/h in one stop of a sweep draw). White noise makes two successive
/// revolution means differ by σ = N·√(1/T₁ + 1/T₂), beyond 4σ almost never; the road's roll rate varies far
/// more between revolutions. A whole revolution also cancels the magnet angles' errors,
/// which a single segment carries. So a standing revolution goes on only when it agrees with
/// the one before it (their means, and each segment with the one of the same place, whose
/// magnet error is the same); the first agreement of a run hands on both. (Holding each
/// revolution back until the next confirmed it also dropped the last one before motion, but
/// cost the vertical axis's heading the freshest revolution: drive draws 4.2 → 4.9×,
/// 3.6 → 4.3× the floor; dropping the first of each run cost it 3.29 → 3.38× on the fixed
/// drive.)
class AxialStillness {
 public:
  struct Block {
    double rate = 0.0;      ///< mean rate beyond the known turn [rad/s]
    double duration = 0.0;  ///< [s]
    double t = 0.0;         ///< end time [s]
  };
  AxialStillness(double noise_density, int magnets);
  /// A standing segment [t0, t1]: its integrated rate beyond the known turn [rad]. The
  /// revolution it completes, when that agrees with the one before (with that one too, the
  /// first time in a run).
  std::optional<Block> add(double integral, double t0, double t1);
  /// Motion, or a segment that cannot be used: the revolution so far and the reference go.
  void interrupt();
  /// Revolutions refused because they disagreed with the one before.
  int refused() const { return refused_; }

 private:
  double noise_density_;
  int magnets_;
  /// At most this many segments a revolution (RmOptions: 2..16 magnets). Fixed storage:
  /// the engine's sample path does not allocate.
  static constexpr int max_segments = 16;
  struct Revolution {
    std::array<double, max_segments> integral{}, duration{};  ///< per place in the revolution
    int n = 0;                                                 ///< places filled
    double rate() const;
    double seconds() const;
  };
  /// The two revolutions agree within 4σ of white noise, in their means and segment by segment.
  bool agree(const Revolution& a, const Revolution& b) const;
  double t_last_ = 0.0;
  bool open_ = false;  ///< t_last_ holds the previous standing segment's end
  Revolution now_;
  std::optional<Revolution> previous_;
  bool previous_used_ = false;  ///< previous_ was handed on (in a block) already
  int refused_ = 0;
};

}  // namespace rimu
