#pragma once
// Building MTData2 payloads item by item (for the simulator, tests and benchmarks).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {

inline constexpr std::uint8_t mtdata2_mid = 0x36;  ///< MID of MTData2

/**
 * @brief Accumulates `XDI | size | data` items into an MTData2 payload.
 *
 * The buffer is reused across clear() calls, so a writer kept alive allocates only while
 * it grows to the largest payload built. Every add_* returns *this for chaining.
 *
 * @code
 * Mtdata2Writer w;
 * w.add_u16(xdi::packet_counter, n).add_u32(xdi::sample_time_fine, stf)
 *  .add_vector(xdi::acceleration, acc).add_vector(xdi::rate_of_turn, gyr)
 *  .add_u32(xdi::status_word, 0);
 * w.append_frame_to(stream);
 * @endcode
 *
 * @throws std::length_error from any add_* whose item data exceeds 255 bytes
 */
class Mtdata2Writer {
 public:
  /// Forgets all items (keeps the capacity).
  void clear() { buf_.clear(); }

  /// An unsigned integer item of 1, 2 or 4 bytes (XDI used as given).
  Mtdata2Writer& add_u8(std::uint16_t xdi, std::uint8_t v);
  Mtdata2Writer& add_u16(std::uint16_t xdi, std::uint16_t v);
  Mtdata2Writer& add_u32(std::uint16_t xdi, std::uint32_t v);

  /**
   * @brief Real values in format `p`.
   *
   * The XDI's precision bits are replaced by `p`; its type and frame bits are kept.
   */
  Mtdata2Writer& add_reals(std::uint16_t xdi, std::span<const double> values,
                           Precision p = Precision::float32);

  /// Three reals (add_reals() of a vector).
  Mtdata2Writer& add_vector(std::uint16_t xdi, const Eigen::Vector3d& v,
                            Precision p = Precision::float32);

  /// Four reals, e.g. a quaternion or DeltaQ as (w, x, y, z).
  Mtdata2Writer& add_vector4(std::uint16_t xdi, const Eigen::Vector4d& v,
                             Precision p = Precision::float32);

  /// An item with arbitrary data bytes (XDI used as given; size = data.size()).
  Mtdata2Writer& add_raw(std::uint16_t xdi, std::span<const std::uint8_t> data);

  /// The payload built so far.
  std::span<const std::uint8_t> payload() const { return buf_; }
  std::size_t size() const { return buf_.size(); }

  /// Appends the payload as a complete MTData2 frame (MID 0x36) to `out`.
  void append_frame_to(std::vector<std::uint8_t>& out, std::uint8_t bid = master_bid) const;

 private:
  std::uint8_t* add_item(std::uint16_t xdi, std::size_t size);

  std::vector<std::uint8_t> buf_;
};

}  // namespace rimu::xbus
