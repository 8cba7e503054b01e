#pragma once
// The RM core as one object: ImuSamples and ReedEdges in (in time order), Outputs and
// RmEvents out. InputConditioner → ControlPointTracker → PhaseModel → BiasEstimator →
// (VehicleDynamics, CouplingLearner, BiasTracker, AxialZupt) → OutputIntegrator.
// Pure computation: no I/O, no clocks, deterministic. No heap allocation per sample.
#include <memory>

#include "core/imu_sample.hpp"
#include "core/output.hpp"
#include "core/reed_edge.hpp"
#include "core/rm/installation.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/rm_status.hpp"

namespace rimu {

/// Receives what the engine produces. Calls happen inside push_sample / push_edge.
class RmSink {
 public:
  virtual ~RmSink() = default;
  virtual void on_output(const Output& out) = 0;
  virtual void on_event(const RmEvent& ev) = 0;
};

class RmEngine {
 public:
  /// `sink` receives every output and event (it outlives the engine); `saved`: installation
  /// constants an earlier run learned (validated by the caller with
  /// InstallationCalibration::validate); applied from the start.
  RmEngine(const RmOptions& options, RmSink& sink, const InstallationCalibration* saved = nullptr);
  ~RmEngine();
  RmEngine(const RmEngine&) = delete;
  RmEngine& operator=(const RmEngine&) = delete;

  /// Samples and edges must arrive in device-time order (an edge after the sample that
  /// precedes it). Out-of-order input is counted and dropped, never a crash. Device time
  /// is int64 ns; the math runs in double seconds since the first input's time (the
  /// engine's epoch), so the resolution does not depend on the device time.
  void push_sample(const ImuSample& s);
  void push_edge(const ReedEdge& e);
  /// End of input: emit what can still be emitted.
  void finish();

  /// The status now, assembled from the engine's parts (a copy: read it per status message,
  /// not per sample).
  RmStatus status() const;
  const RmOptions& options() const;
  /// What is known of the installation now (learned or loaded), for saving.
  InstallationCalibration installation() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rimu
