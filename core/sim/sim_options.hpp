#pragma once
// Options of the simulated rotating MTi-1 (rimu-sim): sensor errors, platform motion, reed
// switch, vehicle and output. Values are in the units their names say (the config file's
// units, docs/simulator.md); the models convert to SI once when they are built.
// config/sim_config reads and writes these from/to JSON under the same key names.
#include "core/expected.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/units.hpp"

namespace rimu::sim {

/// Gyroscope triad errors (defaults: MTi-1, paper Table 1; turn-on biases as the paper's
/// static column implies, Δω ≈ ε(300 s)/300 s).
struct GyroOptions {
  double range_dps = 2000.0;                                    ///< clipping limit ±
  std::array<double, 3> turn_on_bias_dps{0.055, -0.177, 0.019};  ///< constant bias
  std::array<double, 3> bias_instability_dph{10.0, 10.0, 10.0};  ///< ADEV floor of the GM process
  std::array<double, 3> bias_corr_time_s{30.0, 30.0, 30.0};      ///< GM correlation time τc
  std::array<double, 3> noise_density_dps_rthz{0.007, 0.007, 0.007};  ///< white noise N
  std::array<double, 3> scale_error_ppm{0.0, 0.0, 0.0};          ///< 1000 ppm = 0.1 %
  /// Small-angle axis misalignment, off-diagonal terms xy, xz, yx, yz, zx, zy [mrad]:
  /// measured_x picks up m_xy · true_y, … (the general form, before issue 19; the structured
  /// terms below add to it).
  std::array<double, 6> misalignment_mrad{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  // Issue 19 (docs/simulator.md "What the device measures"): typical values within the
  // MTi datasheets' ranges; zero them all for the triad of before.
  /// Non-orthogonality: the y axis tilted towards x, the z axis towards x and y [mrad]
  /// (yx, zx, zy: a lower-triangular gain; x defines the triad).
  std::array<double, 3> non_orthogonality_mrad{0.3, -0.2, 0.25};
  /// Misalignment of the (orthogonalised) triad to the case: a small rotation vector [mrad].
  std::array<double, 3> case_misalignment_mrad{0.6, -0.5, 0.4};
  /// Scale-factor asymmetry a: the gain is (1 + s)(1 + a/2) for positive and (1 + s)(1 − a/2)
  /// for negative inputs of an axis [ppm].
  std::array<double, 3> scale_asymmetry_ppm{150.0, -100.0, 80.0};
  /// g-sensitivity G [°/s/g], row-major 3×3: gyro error = G · specific force (sensor frame).
  std::array<double, 9> g_sensitivity_dps_per_g{0.001, 0.0, 0.0, 0.0, -0.001, 0.0, 0.0, 0.0, 0.0005};
  /// Warm-up transient b_w·exp(−t/τ_w) from power-on (t = 0 the stream's start).
  std::array<double, 3> warmup_bias_dps{0.01, -0.008, 0.005};
  std::array<double, 3> warmup_tau_s{120.0, 120.0, 120.0};
};

/// Accelerometer triad errors ("g" is standard gravity 9.80665 m/s²).
struct AccOptions {
  double range_g = 16.0;
  std::array<double, 3> turn_on_bias_mg{-1.5, 2.0, -2.4};
  std::array<double, 3> bias_instability_mg{0.03, 0.03, 0.03};
  std::array<double, 3> bias_corr_time_s{80.0, 80.0, 80.0};
  std::array<double, 3> noise_density_ug_rthz{120.0, 120.0, 120.0};
  std::array<double, 3> scale_error_ppm{0.0, 0.0, 0.0};
  std::array<double, 6> misalignment_mrad{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::array<double, 3> non_orthogonality_mrad{-0.25, 0.3, -0.15};  ///< as GyroOptions
  std::array<double, 3> case_misalignment_mrad{-0.4, 0.5, -0.6};     ///< as GyroOptions
  std::array<double, 3> scale_asymmetry_ppm{200.0, -150.0, 100.0};   ///< as GyroOptions
  std::array<double, 3> warmup_bias_mg{0.2, -0.15, 0.1};
  std::array<double, 3> warmup_tau_s{180.0, 180.0, 180.0};
};

/// What an Acceleration/RateOfTurn sample means (docs/simulator.md "Sampling").
enum class Sampling {
  point,  ///< the value at the sample's time stamp
  mean,   ///< the mean over the output interval (t − dt, t], from the internal integration
};
/// The frame a DeltaV is expressed in: the sensor frame at its interval's start or end.
enum class DeltaVFrame { start, end };

struct SensorOptions {
  double rate_hz = 100.0;  ///< output rate (sample times are whole 10 kHz ticks)
  Sampling sampling = Sampling::mean;  ///< the MTi-1 as it samples (INTERFACES.md); point: the value at t
  /// The internal (strapdown-integration) rate of `mean`: ≥ 800 Hz and an integer multiple
  /// of rate_hz (within 1e-9), ≤ 100 kHz.
  double internal_rate_hz = 1000.0;  ///< the MTi 1-series digital IMU's 1000 Hz (Xsens base article "Timing of data streams")
  DeltaVFrame deltav_frame = DeltaVFrame::end;
  /// Group delay of the HR outputs (AccelerationHR/RateOfTurnHR): the value at t − delay.
  double hr_delay_s = 0.0;
  GyroOptions gyro;
  AccOptions acc;
};

/// A change of a commanded rate: from `at_s` the rate ramps to `rate_dps`.
struct RateChange {
  double at_s = 0.0;
  double rate_dps = 0.0;
};

/// One rate-ripple harmonic: rate × (1 + amplitude · sin(harmonic · θ + phase)).
struct RippleHarmonic {
  int harmonic = 1;
  double amplitude = 0.0;  ///< relative: 0.02 = 2 %
  double phase_deg = 0.0;
};

struct PlatformOptions {
  double locked_s = 30.0;  ///< standing at magnet 0 before the first spin-up
  double ramp_s = 2.0;     ///< every rate change is a linear ramp this long
  double rate_dps = 150.0; ///< rate after spin-up (signed: + turns counter-clockwise about z)
  /// Later changes (stop, restart, reversal) at absolute times; empty: turn until the end.
  std::vector<RateChange> changes;
  std::vector<RippleHarmonic> ripple{RippleHarmonic{1, 0.02, 0.0}};
  double mount_tilt_deg = 0.0;          ///< the sensor's tilt on the platform: rotation axis vs sensor z
  double mount_tilt_azimuth_deg = 0.0;  ///< direction of the axis in the sensor's x/y plane (from x)
  std::array<double, 3> lever_arm_m{0.0, 0.0, 0.0};  ///< IMU position from the axis, frame S
};

struct ReedOptions {
  int magnets = 4;                      ///< nominally at k·360°/M
  std::vector<double> angle_error_deg;  ///< per magnet (empty: all 0)
  double half_width_deg = 3.0;          ///< closed while |θ − magnet| < half width
  double bounce_s = 0.0;                ///< contact bounce burst length after each edge (0: off)
  double bounce_probability = 1.0;      ///< chance an edge bounces (when bounce_s > 0)
  int bounce_max_pairs = 3;             ///< a burst has 1…max extra open/close pairs
  double miss_probability = 0.0;        ///< chance a closure does not happen
  double spurious_rate_hz = 0.0;        ///< Poisson rate of spurious closures
  double spurious_duration_s = 0.005;   ///< length of one spurious closure
  bool initial_edge = true;             ///< closed at the start: report it as a closing edge
};

/// Ground-vehicle driving profile (docs/simulator.md "Driving"): `none` is a vehicle at a fixed
/// place (attitude_deg, optional yaw_changes); the others generate a route from the seed.
enum class DriveProfile { none, gentle, drive, rough };
/// Where the platform axis points in the vehicle frame V (x forward, y left, z up).
enum class Mounting {
  vertical,      ///< along V z (up): C_B^V = I
  lateral,       ///< along V y (left): C_B^V = Rx(−90°), B x forward, B y down
  longitudinal,  ///< along V x (forward): C_B^V = Ry(90°), B x down, B y left
};
const char* to_string(DriveProfile p);
const char* to_string(Mounting m);
const char* to_string(Sampling s);
const char* to_string(DeltaVFrame f);

/// One explicit route segment: for duration_s the vehicle's longitudinal acceleration goes
/// (jerk-limited) to accel_mps2 and its yaw rate (acceleration-limited) to yaw_rate_dps. With
/// `stop` the vehicle brakes at accel_mps2 (the profile's braking when ≥ 0) until it stands and
/// then stands until the segment ends. The speed never goes negative: a vehicle braking to zero
/// stops and stays until an acceleration > 0.
struct DriveSegment {
  double duration_s = 10.0;
  double accel_mps2 = 0.0;
  double yaw_rate_dps = 0.0;
  bool stop = false;
};

struct VehicleOptions {
  /// Roll, pitch, yaw of the vehicle frame V w.r.t. local level (ENU). With profile none this is
  /// the body's attitude (B = V for the default vertical mounting); while driving the vehicle's
  /// attitude at rest (roll/pitch of the ground, initial heading).
  std::array<double, 3> attitude_deg{0.0, 0.0, 0.0};
  double latitude_deg = 50.45;
  /// Gravity at the start place [m/s²]; 0 (default): normal gravity γ(latitude, 0) there.
  double gravity_mps2 = 0.0;
  bool earth_rate = true;
  double yaw_ramp_s = 1.0;
  std::vector<RateChange> yaw_changes;  ///< yaw rate about local up; empty: static (profile none only)
  DriveProfile profile = DriveProfile::none;
  Mounting mounting = Mounting::vertical;
  /// Standstill after the platform's first spin-up: driving starts at
  /// platform.locked_s + platform.ramp_s + standstill_s.
  double standstill_s = 150.0;
  std::vector<DriveSegment> segments;  ///< explicit route (replaces the generated one); then it stands
  double jerk_mps3 = 0.0;  ///< longitudinal jerk limit (0: the profile's)
  double vibration = 1.0;  ///< scale of the profile's vibration (0: none)
  double road = 1.0;       ///< scale of the profile's road pitch and roll (0: none)
  double terrain = 1.0;    ///< scale of the profile's slopes along and across the road (0: a level road)

  /// Whether the vehicle drives (a profile or explicit segments).
  bool drives() const { return profile != DriveProfile::none || !segments.empty(); }
};

/// MTData2 items the simulated device sends (the vendor's XDI names).
enum class OutputItem {
  packet_counter,
  sample_time_fine,
  sample_time_coarse,
  acceleration,
  rate_of_turn,
  delta_v,
  delta_q,
  status_word,
  acceleration_hr,
  rate_of_turn_hr,
};
enum class OutputPrecision { float32, fp1220, fp1632, float64 };

const char* to_string(OutputItem item);
std::optional<OutputItem> output_item_from_string(std::string_view name);
const char* to_string(OutputPrecision p);
std::optional<OutputPrecision> output_precision_from_string(std::string_view name);
/// Every item, in the order above (for messages listing the allowed names).
const std::vector<OutputItem>& all_output_items();

struct OutputOptions {
  std::vector<OutputItem> items{OutputItem::packet_counter, OutputItem::sample_time_fine,
                                OutputItem::acceleration, OutputItem::rate_of_turn,
                                OutputItem::status_word};
  OutputPrecision precision = OutputPrecision::float32;
  std::uint16_t packet_counter_start = 0;
  std::uint32_t sample_time_fine_start = 0;
  bool bridge_edges = true;      ///< send ReedEdge bridge frames
  int bridge_mid = 0xF1;
  std::uint16_t edge_seq_start = 0;
  double frame_delay_us = 0.0;   ///< bridge: edge times count from sample time + this
};

struct SimOptions {
  double duration_s = 330.0;  ///< simulated time (30 s locked + 300 s turning by default)
  std::uint64_t seed = 1;
  SensorOptions sensor;
  PlatformOptions platform;
  ReedOptions reed;
  VehicleOptions vehicle;
  OutputOptions output;
};

/// Consistency checks the models rely on (single-value ranges are checked by the config
/// reader as well). nullopt when the options are usable, else the field at fault — its path
/// below SimOptions, which is its key's in rimu-sim's config file ("reed/half_width_deg") —
/// and what is wrong.
Expected<void> validate(const SimOptions& options);

/// Realised magnet angles [rad]: k·2π/M + error_k.
std::vector<double> magnet_angles_rad(const ReedOptions& reed);

/// Number of samples the run produces: ⌊duration · rate⌋ (at least 1).
std::uint64_t sample_count(const SimOptions& options);

}  // namespace rimu::sim
