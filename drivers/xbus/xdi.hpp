#pragma once
// XDI: the 16-bit data identifiers of MTData2 items and their bit fields (XBUS.md "MTData2").
#include <cstddef>
#include <cstdint>

namespace rimu::xbus {

/// Numeric format of a real-valued MTData2 item (XDI bits 0-1).
enum class Precision : std::uint8_t {
  float32 = 0,  ///< IEEE-754 single, 4 bytes
  fp1220 = 1,   ///< fixed point 12.20: signed int32 / 2^20, 4 bytes
  fp1632 = 2,   ///< fixed point 16.32: uint32 fraction then int16 integer part, 6 bytes
  float64 = 3,  ///< IEEE-754 double, 8 bytes
};

/// Output coordinate frame of an MTData2 item (XDI bits 2-3).
enum class CoordinateFrame : std::uint8_t {
  enu = 0x0,       ///< east-north-up (default)
  ned = 0x4,       ///< north-east-down
  nwu = 0x8,       ///< north-west-up
  reserved = 0xC,  ///< not defined by the protocol
};

/// XDI constants (type bits only: precision float32, frame ENU), vendor names in comments.
namespace xdi {
inline constexpr std::uint16_t temperature = 0x0810;         ///< Temperature [deg C], 1 real
inline constexpr std::uint16_t utc_time = 0x1010;            ///< UtcTime, 12-byte struct
inline constexpr std::uint16_t packet_counter = 0x1020;      ///< PacketCounter, u16
inline constexpr std::uint16_t sample_time_fine = 0x1060;    ///< SampleTimeFine, u32, 10 kHz
inline constexpr std::uint16_t sample_time_coarse = 0x1070;  ///< SampleTimeCoarse, u32 [s]
inline constexpr std::uint16_t quaternion = 0x2010;          ///< Quaternion (w,x,y,z), 4 reals
inline constexpr std::uint16_t rotation_matrix = 0x2020;     ///< RotationMatrix, 9 reals
inline constexpr std::uint16_t euler_angles = 0x2030;        ///< EulerAngles [deg], 3 reals
inline constexpr std::uint16_t baro_pressure = 0x3010;       ///< BaroPressure [Pa], u32
inline constexpr std::uint16_t delta_v = 0x4010;             ///< DeltaV [m/s], 3 reals
inline constexpr std::uint16_t acceleration = 0x4020;        ///< Acceleration [m/s^2], 3 reals
inline constexpr std::uint16_t free_acceleration = 0x4030;   ///< FreeAcceleration, 3 reals
inline constexpr std::uint16_t acceleration_hr = 0x4040;     ///< AccelerationHR, 3 reals
inline constexpr std::uint16_t rate_of_turn = 0x8020;        ///< RateOfTurn [rad/s], 3 reals
inline constexpr std::uint16_t delta_q = 0x8030;             ///< DeltaQ, 4 reals
inline constexpr std::uint16_t rate_of_turn_hr = 0x8040;     ///< RateOfTurnHR, 3 reals
inline constexpr std::uint16_t magnetic_field = 0xC020;      ///< MagneticField [a.u.], 3 reals
inline constexpr std::uint16_t status_byte = 0xE010;         ///< StatusByte, u8
inline constexpr std::uint16_t status_word = 0xE020;         ///< StatusWord, u32

inline constexpr std::uint16_t type_mask = 0xFFF0;       ///< the data type
inline constexpr std::uint16_t frame_mask = 0x000C;      ///< the coordinate frame
inline constexpr std::uint16_t precision_mask = 0x0003;  ///< the number format
}  // namespace xdi

/// StatusWord bits (XBUS.md) that the core does not look at; the accelerometer and gyro
/// clipping bits 8–13 and 19 are `rimu::status_bits` (core/imu_sample.hpp).
namespace status_word {
inline constexpr std::uint32_t self_test = 1u << 0;
inline constexpr std::uint32_t filter_valid = 1u << 1;
inline constexpr std::uint32_t mag_clip_x = 1u << 14;
inline constexpr std::uint32_t mag_clip_y = 1u << 15;
inline constexpr std::uint32_t mag_clip_z = 1u << 16;
inline constexpr std::uint32_t interpolated = 1u << 20;
inline constexpr std::uint32_t sync_in = 1u << 21;
inline constexpr std::uint32_t sync_out = 1u << 22;
}  // namespace status_word

/// The data type of an XDI (precision and frame bits cleared).
constexpr std::uint16_t xdi_type(std::uint16_t x) { return x & xdi::type_mask; }

/// The number format announced by an XDI.
constexpr Precision xdi_precision(std::uint16_t x) {
  return static_cast<Precision>(x & xdi::precision_mask);
}

/// The coordinate frame announced by an XDI.
constexpr CoordinateFrame xdi_frame(std::uint16_t x) {
  return static_cast<CoordinateFrame>(x & xdi::frame_mask);
}

/// An XDI from a type and the precision and frame bits.
constexpr std::uint16_t make_xdi(std::uint16_t type, Precision p = Precision::float32,
                                 CoordinateFrame f = CoordinateFrame::enu) {
  return static_cast<std::uint16_t>((type & xdi::type_mask) | static_cast<std::uint16_t>(f) |
                                    static_cast<std::uint16_t>(p));
}

/// Bytes of one value in a format: 4, 4, 6 or 8.
constexpr std::size_t precision_width(Precision p) {
  switch (p) {
    case Precision::float32:
    case Precision::fp1220: return 4;
    case Precision::fp1632: return 6;
    case Precision::float64: return 8;
  }
  return 4;
}

/// How an item's data is laid out.
enum class ItemKind : std::uint8_t {
  unsigned_int,  ///< big-endian unsigned integer of `width` bytes; precision bits ignored
  reals,         ///< `count` real values in the item's precision
  utc_time,      ///< the 12-byte UtcTime struct
};

/// What the codec knows about an item type.
struct ItemInfo {
  std::uint16_t type;  ///< XDI with precision and frame bits cleared
  const char* name;    ///< vendor name, e.g. "RateOfTurn"
  ItemKind kind;
  std::uint8_t count;  ///< values (reals) or integer width in bytes (unsigned_int)
};

/// The known item for an XDI (matched on xdi_type()), or nullptr for an unknown one.
const ItemInfo* find_item(std::uint16_t xdi);

/// The vendor name of an XDI ("Acceleration"), or nullptr when the type is unknown.
const char* xdi_name(std::uint16_t xdi);

/// "float32", "fp1220", "fp1632", "float64".
const char* to_string(Precision p);

/// "ENU", "NED", "NWU", "reserved".
const char* to_string(CoordinateFrame f);

}  // namespace rimu::xbus
