#include "drivers/xbus/stream_decoder.hpp"

#include "drivers/xbus/mtdata2_writer.hpp"

namespace rimu::xbus {

StreamDecoder::StreamDecoder(StreamSink& sink, StreamDecoderOptions options)
    : sink_(sink), options_(options), parser_(FrameParserOptions{options.max_payload}) {}

void StreamDecoder::feed(std::span<const std::uint8_t> chunk) {
  parser_.feed(chunk, [this](const Frame& f) { handle(f); });
}

void StreamDecoder::finish() {
  parser_.finish([this](const Frame& f) { handle(f); });
}

void StreamDecoder::handle(const Frame& f) {
  if (f.mid == mtdata2_mid) {
    handle_mtdata2(f);
  } else if (f.mid == options_.bridge_mid) {
    handle_bridge(f);
  } else {
    ++counters_.messages;
    sink_.on_message(f);
  }
}

void StreamDecoder::handle_mtdata2(const Frame& f) {
  ++counters_.mtdata2;
  if (!fast_.decode(f.payload, mtdata2_)) {
    const Expected<std::size_t> decoded = decode_mtdata2(f.payload, mtdata2_);
    if (!decoded) {
      fast_.reset();
      ++counters_.mtdata2_errors;
      sink_.on_rejected(f, decoded.error().what());
      return;
    }
    fast_.learn(f.payload, mtdata2_);
  }
  const Mtdata2Sample& m = mtdata2_;
  if (m.packet_counter) {
    const std::uint16_t c = *m.packet_counter;
    if (have_counter_) {
      counters_.lost_samples += static_cast<std::uint16_t>(c - last_counter_ - 1);
    }
    have_counter_ = true;
    last_counter_ = c;
  }
  if (!m.sample_time_fine) {
    ++counters_.no_time;
    sink_.on_rejected(f, "MTData2 without SampleTimeFine");
    return;
  }
  const std::uint32_t stf = *m.sample_time_fine;
  if (have_time_ && stf < last_stf_) {
    if (last_stf_ - stf > 0x80000000u) {
      stf_epoch_ += std::uint64_t{1} << 32;
      ++counters_.time_wraps;
    } else {
      ++counters_.time_regressions;
    }
  }
  have_time_ = true;
  last_stf_ = stf;
  last_t_ = static_cast<double>(stf_epoch_ + stf) / 10000.0;

  const std::optional<Eigen::Vector3d>& acc = m.acceleration_hr ? m.acceleration_hr : m.acceleration;
  const std::optional<Eigen::Vector3d>& gyr = m.rate_of_turn_hr ? m.rate_of_turn_hr : m.rate_of_turn;
  if (!acc || !gyr) {
    ++counters_.no_motion;
    sink_.on_rejected(f, !acc ? "MTData2 without Acceleration" : "MTData2 without RateOfTurn");
    return;
  }
  ImuSample s;
  s.t = last_t_;
  s.acc = *acc;
  s.gyr = *gyr;
  s.status = m.status_word ? *m.status_word : (m.status_byte ? *m.status_byte : 0u);
  s.counter = m.packet_counter.value_or(0);
  ++counters_.samples;
  sink_.on_sample(s);
}

void StreamDecoder::handle_bridge(const Frame& f) {
  const Expected<BridgeEdge> e = decode_bridge_edge(f.payload);
  if (!e) {
    ++counters_.bad_edges;
    sink_.on_rejected(f, e.error().what());
    return;
  }
  if (e->level > 1) {
    ++counters_.bad_edges;
    sink_.on_rejected(f, "bridge edge level is neither 0 (open) nor 1 (closed)");
    return;
  }
  if (have_seq_ && e->seq == last_seq_) {
    ++counters_.bad_edges;
    sink_.on_rejected(f, "bridge edge repeats the previous seq");
    return;
  }
  const std::uint32_t lost = have_seq_ ? static_cast<std::uint16_t>(e->seq - last_seq_ - 1) : 0u;
  have_seq_ = true;
  last_seq_ = e->seq;
  counters_.lost_edges += lost;
  if (!have_time_) {
    ++counters_.edges_without_time;
    sink_.on_rejected(f, "bridge edge before any MTData2 with SampleTimeFine");
    return;
  }
  ReedEdge r;
  r.t = last_t_ + (options_.frame_delay_us + static_cast<double>(e->elapsed_us)) * 1e-6;
  r.closed = e->level == 1;
  r.lost_before = lost;
  ++counters_.edges;
  sink_.on_edge(r);
}

}  // namespace rimu::xbus
