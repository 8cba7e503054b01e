#pragma once
// Where learned installation constants go (the state directory's CalibrationSaver), called
// on the pipeline's thread after an event that teaches them.
#include "core/rm/installation.hpp"

namespace rimu::pipeline {

class InstallationSink {
 public:
  virtual ~InstallationSink() = default;
  virtual void on_installation(const InstallationCalibration& c) = 0;
};

}  // namespace rimu::pipeline
