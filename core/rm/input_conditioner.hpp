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
class InputConditioner {
 public:
  explicit InputConditioner(const RmOptions& o) : o_(o) {}

  /// The conditioned sample, or nothing when it was dropped (counted in `c`).
  std::optional<BufferedSample> condition(const ImuSample& s, double axial_bias, RmCounters& c);

  bool have() const { return have_; }
  double last_t() const { return last_t_; }
  double cum() const { return cum_; }  ///< cumulative axial angle at the last sample
  double nominal_dt() const { return nominal_dt_; }
  double last_interval() const { return last_h_; }  ///< interval before the last sample (0: first)

 private:
  const RmOptions& o_;
  bool have_ = false;
  double last_t_ = 0.0, last_rate_ = 0.0, cum_ = 0.0, last_h_ = 0.0;
  double nominal_dt_ = 0.0;
  int dt_count_ = 0;
};

}  // namespace rimu
