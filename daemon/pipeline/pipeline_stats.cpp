#include "daemon/pipeline/pipeline_stats.hpp"

namespace rimu::pipeline {

PipelineCounters PipelineStats::snapshot() const {
  PipelineCounters c;
  c.input_drops = get(input_drops);
  c.output_drops = get(output_drops);
  c.record_drops = get(record_drops);
  return c;
}

}  // namespace rimu::pipeline
