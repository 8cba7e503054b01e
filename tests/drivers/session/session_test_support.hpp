#pragma once
// Helpers of the session tests: MTData2 frames as a streaming MTi-1 sends them.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::session::test {

/// Appends one MTData2 frame (counter, time, acceleration, rate of turn, status).
inline void append_mtdata2(std::vector<std::uint8_t>& out, std::uint16_t counter) {
  xbus::Mtdata2Writer w;
  w.add_u16(xbus::xdi::packet_counter, counter)
      .add_u32(xbus::xdi::sample_time_fine, 100u * counter)
      .add_vector(xbus::xdi::acceleration, Eigen::Vector3d(0.0, 0.0, 9.81))
      .add_vector(xbus::xdi::rate_of_turn, Eigen::Vector3d(0.0, 0.0, 2.6))
      .add_u32(xbus::xdi::status_word, 0);
  w.append_frame_to(out);
}

}  // namespace rimu::session::test
