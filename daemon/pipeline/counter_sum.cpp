#include "daemon/pipeline/counter_sum.hpp"

namespace rimu::pipeline {

xbus::FrameParserCounters operator+(const xbus::FrameParserCounters& a, const xbus::FrameParserCounters& b) {
  xbus::FrameParserCounters s;
  s.bytes = a.bytes + b.bytes;
  s.frames = a.frames + b.frames;
  s.bad_checksum = a.bad_checksum + b.bad_checksum;
  s.oversize = a.oversize + b.oversize;
  s.truncated = a.truncated + b.truncated;
  s.resyncs = a.resyncs + b.resyncs;
  s.bytes_skipped = a.bytes_skipped + b.bytes_skipped;
  return s;
}

xbus::StreamCounters operator+(const xbus::StreamCounters& a, const xbus::StreamCounters& b) {
  xbus::StreamCounters s;
  s.mtdata2 = a.mtdata2 + b.mtdata2;
  s.samples = a.samples + b.samples;
  s.lost_samples = a.lost_samples + b.lost_samples;
  s.mtdata2_errors = a.mtdata2_errors + b.mtdata2_errors;
  s.no_time = a.no_time + b.no_time;
  s.no_motion = a.no_motion + b.no_motion;
  s.time_wraps = a.time_wraps + b.time_wraps;
  s.time_regressions = a.time_regressions + b.time_regressions;
  s.edges = a.edges + b.edges;
  s.lost_edges = a.lost_edges + b.lost_edges;
  s.bad_edges = a.bad_edges + b.bad_edges;
  s.edges_without_time = a.edges_without_time + b.edges_without_time;
  s.messages = a.messages + b.messages;
  return s;
}

}  // namespace rimu::pipeline
