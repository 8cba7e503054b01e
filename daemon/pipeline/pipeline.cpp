#include "daemon/pipeline/pipeline.hpp"

namespace rimu::pipeline {

// Each stage is handed the next before that is constructed (a reference, used only once
// data flows; the decoder of each link is given the core stage); the output stage reads the
// stages before it.
Pipeline::Pipeline(const PipelineOptions& options, MessageSink& sink, PipelineStats& stats, LiveSummary& summary,
                   ByteSink* tap, const InstallationCalibration* saved, InstallationSink* learned)
    : clock_(options.host_clock, options.clock),
      input_(options.input, clock_, tap),
      core_(options.rm, clock_, output_, stats, saved, options.device_status_period_s),
      output_(sink, Upstream{input_, clock_, core_}, stats, summary, options.output, learned) {}

void Pipeline::link_up(std::string_view description) {
  input_.link_up(core_);
  LinkNote n;
  n.change = LinkChange::up;
  n.text = description;
  core_.link(n);
}

void Pipeline::link_down(std::string_view reason) {
  input_.link_down();
  LinkNote n;
  n.change = LinkChange::down;
  n.text = reason;
  core_.link(n);
}

void Pipeline::link_note(const LinkNote& note) { core_.link(note); }

void Pipeline::link_note(LinkChange change, std::string_view text) {
  LinkNote n;
  n.change = change;
  n.text = text;
  core_.link(n);
}

}  // namespace rimu::pipeline
