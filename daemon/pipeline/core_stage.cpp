#include "daemon/pipeline/core_stage.hpp"

#include <fmt/format.h>

#include <cmath>

#include "daemon/pipeline/output_stage.hpp"

namespace rimu::pipeline {

const char* to_string(LinkChange c) {
  switch (c) {
    case LinkChange::up: return "link_up";
    case LinkChange::down: return "link_down";
    case LinkChange::configuring: return "configuring";
    case LinkChange::configured: return "configured";
    case LinkChange::configure_failed: return "configure_failed";
  }
  return "?";
}

CoreStage::CoreStage(const RmOptions& options, HostClock& clock, OutputStage& output, PipelineStats& stats,
                     const InstallationCalibration* saved, double status_period_s)
    : options_(options),
      clock_(clock),
      output_(output),
      stats_(stats),
      engine_(std::make_unique<RmEngine>(options, output_, saved)),
      pacer_(status_period_s) {}

CoreStage::~CoreStage() = default;

void CoreStage::on_samples(std::span<const ImuSample> samples) {
  for (const ImuSample& s : samples) on_sample(s);
}

void CoreStage::on_sample(const ImuSample& s) {
  SampleIn in;
  in.sample = s;
  if (const std::optional<double> offset = clock_.stamp(s.t_ns)) {
    in.unix_offset = *offset;
    in.has_time_map = true;
  }
  sample(in);
  // After the sample's outputs (replay: device time paces `status`).
  if (pacer_.due(to_seconds(s.t_ns))) output_.send_status(0.0, false);
}

void CoreStage::on_edge(const ReedEdge& e) {
  if (!holding_) {
    edge(e);
    return;
  }
  if (held_edge_count_ == max_held_edges) resolve(false);  // no sample to decide: a damaged frame's
  if (holding_) {
    held_edges_[held_edge_count_++] = e;
  } else {
    edge(e);
  }
}

void CoreStage::link(const LinkNote& note) {
  if (holding_) resolve(false);  // the link ends before anything confirmed it
  if (note.change == LinkChange::up) after_link_up_ = true;
  output_.link(note, have_t_ ? to_seconds(last_t_) : NAN);
}

void CoreStage::raw(const SampleIn& in) {
  const std::uint64_t seq = raw_seq_++;
  if (!raw_wanted_) return;
  output_.raw(in.sample, seq, in.has_time_map ? std::optional<double>(to_seconds(in.sample.t_ns) + in.unix_offset) : std::nullopt);
}

void CoreStage::sample(const SampleIn& in) {
  raw(in);  // as reported, also one the engine will drop as out of order
  if (holding_) {
    // The sample after one that went back decides: does it continue the new time line?
    resolve(in.sample.t_ns >= held_.sample.t_ns && in.sample.t_ns < last_t_);
  }
  if (after_link_up_) {
    after_link_up_ = false;
    if (have_t_ && in.sample.t_ns < last_t_) restart(in.sample.t_ns, "on the new link");
  } else if (have_t_ && in.sample.t_ns < last_t_) {
    holding_ = true;
    held_ = in;
    held_edge_count_ = 0;
    return;
  }
  feed(in);
}

void CoreStage::resolve(bool restarted) {
  holding_ = false;
  if (restarted) {
    restart(held_.sample.t_ns, "and went on from there");
    feed(held_);
  } else {
    engine_->push_sample(held_.sample);  // out of order: the engine drops and counts it
    PipelineStats::bump(stats_.samples_in);
  }
  for (std::size_t i = 0; i < held_edge_count_; ++i) edge(held_edges_[i]);
  held_edge_count_ = 0;
}

void CoreStage::restart(DeviceNs t, const char* how) {
  engine_->finish();
  output_.event(to_seconds(t), "stream_restarted",
                fmt::format("device time went back from {:.4f} s to {:.4f} s {}: the device restarted, RM starts afresh",
                            to_seconds(last_t_), to_seconds(t), how));
  const InstallationCalibration known = engine_->installation();  // what the installation taught so far
  carried_ += engine_->status().counters;
  // The old engine goes before the new one is made: its sample buffer (780 kB at 1 kHz)
  // would otherwise sit beside the new one's, and glibc kept the room of both (the soak's
  // one step of +784 kB RSS at a restart, scripts/soak.sh).
  engine_.reset();
  engine_ = std::make_unique<RmEngine>(options_, output_, &known);
  fresh_engine_ = true;
}

void CoreStage::feed(const SampleIn& in) {
  if (in.has_time_map) {
    unix_offset_ = in.unix_offset;
    has_time_map_ = true;
  }
  last_t_ = in.sample.t_ns;
  have_t_ = true;
  engine_->push_sample(in.sample);
  PipelineStats::bump(stats_.samples_in);
}

void CoreStage::edge(const ReedEdge& e) {
  if (fresh_engine_) {
    fresh_engine_ = false;
    ReedEdge first = e;
    first.lost_before = 0;
    engine_->push_edge(first);
    return;
  }
  engine_->push_edge(e);
}

void CoreStage::finish() {
  if (holding_) resolve(false);
  engine_->finish();
}

}  // namespace rimu::pipeline
