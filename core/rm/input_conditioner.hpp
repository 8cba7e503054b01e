#pragma once
// Input conditioning of the RM core: raw samples checked, gaps found, the axial angle
// integrated, and the result kept in the sample buffer.
#include <cstdint>
#include <optional>

#include "core/imu_sample.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/rm_status.hpp"
#include "core/rm/sample_buffer.hpp"

namespace rimu {

/// Non-finite samples and samples not after the previous one are counted and dropped; an
/// interval over `gap_factor` × the nominal one is a gap (counted, flagged on the sample).
/// The cumulative angle integrates w = ω_z − axial bias with the trapezoid rule (item 5).
/// A `mean` sample (RmOptions::sampling) and an increment (SampleKind::increments) hold at
/// the middle of their interval: the buffer keeps them at stamp − h/2 (h the interval; the
/// nominal one after a gap; 0 for the very first sample), so that every angle the core takes
/// for them — the gyro phase, the platform model's — is the interval's mid-angle; a mean's
/// in-plane gain undoes its sinc. An HR sample holds at stamp − RmOptions::hr_delay_s.
class InputConditioner {
 public:
  explicit InputConditioner(const RmOptions& o) : o_(o) {}

  /// The conditioned sample, or nothing when it was dropped (counted in `c`).
  /// `t`: the sample's time in the engine's seconds (RmEngine: since its epoch), not s.t_ns.
  std::optional<BufferedSample> condition(const ImuSample& s, double t, double axial_bias, RmCounters& c);

  bool have() const { return have_; }
  double last_t() const { return last_t_; }
  double cum() const { return cum_; }  ///< cumulative axial angle at the last sample
  double nominal_dt() const { return nominal_dt_; }
  double last_interval() const { return last_h_; }  ///< interval before the last sample (0: first)

 private:
  const RmOptions& o_;
  bool have_ = false;
  double last_t_ = 0.0, last_rate_ = 0.0, cum_ = 0.0, last_h_ = 0.0;
  double last_mid_ = 0.0;  ///< the previous sample's buffered time
  double nominal_dt_ = 0.0;
  int dt_count_ = 0;
};

}  // namespace rimu
