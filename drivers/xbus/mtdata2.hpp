#pragma once
// MTData2 (MID 0x36) payload decoding: a fast typed path and an item-by-item walk.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/expected.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {

/// The UtcTime item (12 bytes: ns u32, year u16, month, day, hour, minute, second, flags).
struct UtcTime {
  std::uint32_t nanosecond = 0;
  std::uint16_t year = 0;
  std::uint8_t month = 0;
  std::uint8_t day = 0;
  std::uint8_t hour = 0;
  std::uint8_t minute = 0;
  std::uint8_t second = 0;
  std::uint8_t flags = 0;  ///< validity bits as sent
};

/**
 * @brief The known items of one MTData2 message, converted to doubles.
 *
 * An item absent from the message is an empty optional. Real values are decoded from the
 * format their size implies (see decode_mtdata2()), so they do not depend on it.
 */
struct Mtdata2Sample {
  std::optional<std::uint16_t> packet_counter;      ///< PacketCounter (wraps at 2^16)
  std::optional<std::uint32_t> sample_time_fine;    ///< SampleTimeFine [1e-4 s] (wraps at 2^32)
  std::optional<std::uint32_t> sample_time_coarse;  ///< SampleTimeCoarse [s]
  std::optional<UtcTime> utc_time;                  ///< UtcTime
  std::optional<double> temperature;                ///< Temperature [deg C]
  std::optional<Eigen::Vector4d> quaternion;        ///< Quaternion (w, x, y, z)
  std::optional<Eigen::Matrix3d> rotation_matrix;   ///< RotationMatrix, filled column by column
  std::optional<Eigen::Vector3d> euler_angles;      ///< EulerAngles (roll, pitch, yaw) [deg]
  std::optional<double> baro_pressure;              ///< BaroPressure [Pa]
  std::optional<Eigen::Vector3d> delta_v;           ///< DeltaV [m/s]
  std::optional<Eigen::Vector3d> acceleration;      ///< Acceleration [m/s^2]
  std::optional<Eigen::Vector3d> free_acceleration; ///< FreeAcceleration [m/s^2]
  std::optional<Eigen::Vector3d> acceleration_hr;   ///< AccelerationHR [m/s^2]
  std::optional<Eigen::Vector3d> rate_of_turn;      ///< RateOfTurn [rad/s]
  std::optional<Eigen::Vector4d> delta_q;           ///< DeltaQ (w, x, y, z)
  std::optional<Eigen::Vector3d> rate_of_turn_hr;   ///< RateOfTurnHR [rad/s]
  std::optional<Eigen::Vector3d> magnetic_field;    ///< MagneticField [a.u.]
  std::optional<std::uint8_t> status_byte;          ///< StatusByte
  std::optional<std::uint32_t> status_word;         ///< StatusWord (status_bits::, status_word:: bits)
  /// Coordinate frame bits of the orientation items (Quaternion, RotationMatrix,
  /// EulerAngles) and FreeAcceleration; of the first such item when they differ.
  std::optional<CoordinateFrame> frame;
  std::uint16_t unknown_items = 0;  ///< items of an unknown XDI (skipped by their size)

  /// Empties every field (cheaply: only the optionals' flags are touched).
  void clear();
};

/**
 * @brief Decodes an MTData2 payload into its known items (the fast, typed path).
 *
 * Rules:
 * - the payload is a sequence of `XDI u16 | size u8 | data`, and the cursor always
 *   advances by the size byte;
 * - real items are read in the XDI's precision when the size agrees with it, otherwise in
 *   the format the size implies (4 bytes per value: float32, 6: 16.32, 8: float64): a
 *   device was seen sending 4 bytes under a double-precision XDI;
 * - integer items (PacketCounter, SampleTimeFine, ..., BaroPressure, Status*) ignore the
 *   precision bits and must have their size (BaroPressure also accepts 6 or 8 bytes as a
 *   real);
 * - unknown XDIs are skipped and counted.
 *
 * @param payload the MTData2 payload (no frame header)
 * @param out     cleared, then filled; meaningless after an error
 * @return the number of items, or an error with the reason when an item has size 0,
 *         runs past the payload, the items do not tile the payload exactly, or a known
 *         item has a size it cannot have. Never a partial sample.
 */
Expected<std::size_t> decode_mtdata2(std::span<const std::uint8_t> payload, Mtdata2Sample& out);

/// The SampleTimeFine of an MTData2 payload without decoding the rest (the input stage
/// orders spliced edges by it, rimu-sim --play paces by it); nullopt when absent or when the
/// items run past the payload before it.
std::optional<std::uint32_t> peek_sample_time_fine(std::span<const std::uint8_t> payload);

// ---- item walk (rimuctl decode, diagnostics) -------------------------------------------

/// One raw item of an MTData2 payload, viewed in place.
struct Mtdata2Item {
  std::uint16_t xdi = 0;
  std::span<const std::uint8_t> data;  ///< `size` bytes
  std::size_t offset = 0;              ///< offset of the XDI in the payload
};

/// Checks that the items tile the payload exactly (no size 0, no overrun, no trailing
/// bytes); returns the number of items.
Expected<std::size_t> check_mtdata2_layout(std::span<const std::uint8_t> payload);

/**
 * @brief Calls on_item(const Mtdata2Item&) for each item, if the layout is valid.
 *
 * @return the item count, or the layout error (then on_item is never called)
 */
template <class OnItem>
Expected<std::size_t> walk_mtdata2(std::span<const std::uint8_t> payload, OnItem&& on_item) {
  Expected<std::size_t> layout = check_mtdata2_layout(payload);
  if (!layout) return layout;
  for (std::size_t i = 0; i < payload.size();) {
    const std::size_t size = payload[i + 2];
    Mtdata2Item item;
    item.xdi = load_be16(&payload[i]);
    item.data = payload.subspan(i + 3, size);
    item.offset = i;
    on_item(static_cast<const Mtdata2Item&>(item));
    i += 3 + size;
  }
  return layout;
}

/// One item decoded generically.
struct Mtdata2Value {
  const ItemInfo* info = nullptr;  ///< nullptr: unknown XDI, see `raw`
  std::uint16_t xdi = 0;
  std::span<const std::uint8_t> raw;          ///< the item's data bytes
  ItemKind kind = ItemKind::unsigned_int;     ///< meaningful when info != nullptr
  Precision precision = Precision::float32;   ///< format used for reals (from the size)
  CoordinateFrame frame = CoordinateFrame::enu;
  std::uint8_t count = 0;                     ///< values in `reals`
  std::array<double, 9> reals{};              ///< kind == reals
  std::uint64_t integer = 0;                  ///< kind == unsigned_int
  UtcTime utc;                                ///< kind == utc_time
};

/// Decodes one item by the rules of decode_mtdata2(); unknown XDIs succeed with info null.
Expected<Mtdata2Value> decode_item(const Mtdata2Item& item);

}  // namespace rimu::xbus
