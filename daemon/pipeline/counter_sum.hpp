#pragma once
// Sums of the codec's counters, so that `status` counts over every link, not just the
// current one (each link gets a fresh decoder).
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

xbus::FrameParserCounters operator+(const xbus::FrameParserCounters& a, const xbus::FrameParserCounters& b);
xbus::StreamCounters operator+(const xbus::StreamCounters& a, const xbus::StreamCounters& b);

}  // namespace rimu::pipeline
