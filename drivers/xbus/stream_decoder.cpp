#include "drivers/xbus/stream_decoder.hpp"

#include <algorithm>
#include <cstring>

#include "drivers/xbus/mtdata2_writer.hpp"

namespace rimu::xbus {

StreamDecoder::StreamDecoder(StreamSink& sink, StreamDecoderOptions options)
    : sink_(sink),
      options_(options),
      parser_(FrameParserOptions{options.max_payload}),
      increments_(options.nominal_interval_s) {}

void StreamDecoder::feed(std::span<const std::uint8_t> chunk) {
  const std::uint8_t* const data = chunk.data();
  const std::size_t n = chunk.size();
  std::size_t pos = 0;
  while (pos < n) {
    if (parser_.pending() == 0 && fast_.active()) {
      pos += fast_run(data + pos, n - pos);
      if (pos == n) break;
    }
    const std::size_t take = parser_.pending() != 0 ? std::min(parser_.bytes_wanted(), n - pos)
                                                    : parser_step(data + pos, n - pos);
    parser_.feed(std::span(data + pos, take), [this](const Frame& f) { handle(f); });
    pos += take;
  }
}

std::size_t StreamDecoder::fast_run(const std::uint8_t* p, std::size_t n) {
  switch (fast_.block_count()) {  // the common MTi-1 layouts are 2 to 4 blocks long
    case 2: return fast_run_blocks<2>(p, n);
    case 3: return fast_run_blocks<3>(p, n);
    case 4: return fast_run_blocks<4>(p, n);
    default: return fast_run_blocks<0>(p, n);
  }
}

template <std::size_t Blocks>
std::size_t StreamDecoder::fast_run_blocks(const std::uint8_t* p, std::size_t n) {
  // Locals, so the compiler keeps them in registers over the run (the stores into batch_
  // could otherwise alias them).
  const std::size_t size = fast_.frame_size();
  const bool counted = fast_.has_counter();
  const ItemOffsets at = fast_.offsets();
  std::array<FrameBlock, Blocks != 0 ? Blocks : 1> fixed;
  const FrameBlock* blocks = fast_.blocks();
  if constexpr (Blocks != 0) {
    std::copy_n(fast_.blocks(), Blocks, fixed.begin());
    blocks = fixed.data();
  }
  const std::size_t block_count = fast_.block_count();
  SampleSequence seq = sequence_;
  std::size_t pos = 0;
  std::size_t batched = 0;
  // The decoder's state is brought up to date before the sink sees the samples.
  const auto hand_over = [&] {
    sequence_ = seq;
    counters_.mtdata2 += batched;
    counters_.samples += batched;
    parser_.note_consumed(batched * size, batched);
    sink_.on_samples(std::span<const ImuSample>(batch_.data(), batched));
    batched = 0;
  };
  while (pos + size <= n && frame_matches<Blocks>(blocks, block_count, size, p + pos)) {
    ImuSample& s = batch_[batched];
    const std::uint32_t stf = at.decode(p + pos, s);
    s.t_ns = seq.note_time(stf);
    if (counted) seq.note_counter(s.counter);
    pos += size;
    if (++batched == batch_.size()) hand_over();
  }
  if (batched != 0) hand_over();
  return pos;
}

std::size_t StreamDecoder::parser_step(const std::uint8_t* p, std::size_t n) const {
  if (p[0] != preamble) {
    const void* fa = std::memchr(p, preamble, n);
    return fa != nullptr ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(fa) - p) : n;
  }
  if (n < standard_header_size || p[3] == extended_length) return n;
  const std::size_t total = standard_header_size + p[3] + 1;
  return total <= n ? total : n;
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
  ImuSample fast;
  std::uint32_t stf = 0;
  if (fast_.decode(f.bytes, fast, stf)) {
    fast.t_ns = sequence_.note_time(stf);
    if (fast_.has_counter()) sequence_.note_counter(fast.counter);
    ++counters_.samples;
    sink_.on_sample(fast);
    return;
  }
  const Expected<std::size_t> decoded = decode_mtdata2(f.payload, mtdata2_);
  if (!decoded) {
    fast_.reset();
    ++counters_.mtdata2_errors;
    sink_.on_rejected(f, decoded.error().what());
    return;
  }
  // The fast path reads rates (HR first): with increments every frame takes the full decoder.
  if (options_.inertial == InertialInput::rates) fast_.learn(f, mtdata2_);
  const Mtdata2Sample& m = mtdata2_;
  const std::uint64_t lost = sequence_.lost_samples, restarts = sequence_.time_regressions;
  const DeviceNs t = m.sample_time_fine ? sequence_.note_time(*m.sample_time_fine) : 0;
  if (m.packet_counter) sequence_.note_counter(*m.packet_counter);
  if (!m.sample_time_fine) {
    ++counters_.no_time;
    sink_.on_rejected(f, "MTData2 without SampleTimeFine");
    return;
  }
  const double dt =
      increments_.note_time(t, sequence_.lost_samples == lost && sequence_.time_regressions == restarts);
  ImuSample s;
  s.t_ns = t;
  const bool have_increments = m.delta_q && m.delta_v;
  if (options_.inertial == InertialInput::increments && have_increments) {
    const std::optional<Eigen::Vector3d> angle = rotation_vector(*m.delta_q);
    if (!angle || !m.delta_v->allFinite()) {
      ++counters_.mtdata2_errors;
      sink_.on_rejected(f, !angle ? "MTData2 DeltaQ is not a finite unit quaternion"
                                  : "MTData2 DeltaV is not finite");
      return;
    }
    s.gyr = *angle / dt;
    s.acc = delta_v_in_mid_frame(*m.delta_v, *angle, options_.deltav_frame) / dt;
    s.kind = SampleKind::increments;
  } else {
    // increments wanted but absent: Acceleration / RateOfTurn are interval means as well
    // (Xsens' inverse strapdown integration), the HR items are not.
    const bool hr = options_.inertial == InertialInput::rates;
    const std::optional<Eigen::Vector3d>& acc = hr && m.acceleration_hr ? m.acceleration_hr : m.acceleration;
    const std::optional<Eigen::Vector3d>& gyr = hr && m.rate_of_turn_hr ? m.rate_of_turn_hr : m.rate_of_turn;
    if (!acc || !gyr) {
      ++counters_.no_motion;
      const char* why = options_.inertial == InertialInput::increments
                            ? (!m.delta_q ? "MTData2 without DeltaQ (device.inertial: increments)"
                                          : "MTData2 without DeltaV (device.inertial: increments)")
                        : have_increments ? "MTData2 with DeltaQ/DeltaV but without Acceleration/RateOfTurn: "
                                            "set device.inertial to \"increments\""
                        : !acc            ? "MTData2 without Acceleration"
                                          : "MTData2 without RateOfTurn";
      sink_.on_rejected(f, why);
      return;
    }
    s.acc = *acc;
    s.gyr = *gyr;
    if (&acc == &m.acceleration_hr || &gyr == &m.rate_of_turn_hr) s.kind = SampleKind::high_rate;
  }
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
  // After a device restart (time went back) the bridge's count is taken afresh as well: a
  // bridge powered with the device counts from 0 again. (A bridge that kept counting loses
  // at most the count of edges missed across the restart.)
  if (edge_regressions_ != sequence_.time_regressions) {
    edge_regressions_ = sequence_.time_regressions;
    have_seq_ = false;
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
  if (!sequence_.have_time) {
    ++counters_.edges_without_time;
    sink_.on_rejected(f, "bridge edge before any MTData2 with SampleTimeFine");
    return;
  }
  ReedEdge r;
  r.t_ns = add_seconds(sequence_.last_t_ns, (options_.frame_delay_us + static_cast<double>(e->elapsed_us)) * 1e-6);
  r.closed = e->level == 1;
  r.lost_before = lost;
  ++counters_.edges;
  sink_.on_edge(r);
}

}  // namespace rimu::xbus
