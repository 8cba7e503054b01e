#pragma once
// Options of the RM core: the `rm` and `reed` config sections (INTERFACES.md) plus `site`.
// Validation of each value lives here, next to the field (ARCHITECTURE.md).
#include <optional>
#include <string>

#include "core/output.hpp"

namespace rimu {

enum class BiasMethod { harmonic, mean };   ///< `rm.bias`
enum class IndexAcquisition { start, wide };  ///< `reed.index`

struct RmOptions {
  // --- rm ---
  RmMode mode = RmMode::increment;
  int points = 4;  ///< control points used per revolution: 1 | 2 | 4
  BiasMethod bias = BiasMethod::harmonic;
  bool axial_calibration = true;   ///< METHOD.md item 7
  bool magnet_calibration = true;  ///< METHOD.md item 4
  double passthrough_period_s = 0.5;  ///< max interval of rm:false outputs when not rotating
  double axial_bias_window_s = 10.0;  ///< max locked time averaged for the axial bias
  int axial_scale_revs = 3;           ///< revolutions used for the axial scale error

  // --- reed ---
  int magnets = 4;  ///< magnets per revolution, equally spaced nominally
  IndexAcquisition index = IndexAcquisition::start;
  double debounce_s = 0.003;   ///< edges closer than this to the previous edge are bounce
  double stall_factor = 2.0;   ///< stalled after this many expected intervals without a closure

  // --- site ---
  std::optional<double> latitude_deg;  ///< lets axial calibration keep the Earth's rate

  /// Empty when valid; otherwise "<field>: <what is wrong>" for the first bad field,
  /// the field named by its config key (e.g. "points").
  std::optional<std::string> validate() const;
};

}  // namespace rimu
