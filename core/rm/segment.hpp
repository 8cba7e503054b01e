#pragma once
// A closed segment: the platform's turn from one control point to the next, as every
// consumer in the engine takes it (BiasEstimator, VehicleDynamics, AxialZupt,
// OutputIntegrator, the calibrations).
#include <cstddef>
#include <cstdint>

#include "core/rm/phase_model.hpp"

namespace rimu {

/// One segment between two successive control points, built once when its closing control
/// point is accepted (RmEngine) and handed on by const reference.
///
/// Frames and units: times are device time [s]; angles are about the platform's rotation
/// axis, the body frame's z (docs/method-implementation.md, "Frames") [rad]. `phase.a0`,
/// `phase.a1` are the cumulative axial gyro angle of ω_z − axial bias at the two control
/// points (SampleBuffer::angle); `phase.alpha0` is the opening magnet's angle in the body
/// frame and `phase.delta` the known signed turn from it to the closing magnet
/// (MagnetCalibration). Positions count magnet steps since the index was acquired (signed;
/// p mod M is the magnet, ControlPointTracker::position).
struct Segment {
  PhaseSegment phase;   ///< the segment's gyro phase (t0, t1, a0, a1, alpha0, delta; no profile)
  std::int64_t p0 = 0;  ///< absolute magnet position of the opening control point
  std::int64_t p1 = 0;  ///< absolute magnet position of the closing control point
  int magnet = -1;      ///< magnet of the closing control point (0..M−1)
  int direction = 0;    ///< +1 / −1: the sign of the known turn `phase.delta`
  /// Its samples may be used (bias windows, vehicle dynamics, calibrations): no gap, clip or
  /// buffer overflow since the opening control point, the buffer still holds its start, the
  /// gyro turned the known way, a non-zero duration, and the platform's direction is the
  /// previous segment's.
  bool usable = false;
  /// The buffer indices [i0, i1) of its samples, those with t in (t0, t1]
  /// (SampleBuffer::upper_index): valid while the segment is processed (the buffer is
  /// trimmed only after the sample whose arrival closed it).
  std::size_t i0 = 0, i1 = 0;

  double t0() const { return phase.t0; }  ///< opening control point's time [s]
  double t1() const { return phase.t1; }  ///< closing control point's time [s]
  double duration() const { return phase.duration(); }  ///< [s]
  /// The platform's mean rate over the segment, signed [rad/s] (0: zero duration).
  double rate() const { return duration() > 0.0 ? phase.delta / duration() : 0.0; }
};

}  // namespace rimu
