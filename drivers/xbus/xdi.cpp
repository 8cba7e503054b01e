#include "drivers/xbus/xdi.hpp"

#include <array>

namespace rimu::xbus {
namespace {

constexpr std::array<ItemInfo, 19> items{{
    {xdi::temperature, "Temperature", ItemKind::reals, 1},
    {xdi::utc_time, "UtcTime", ItemKind::utc_time, 12},
    {xdi::packet_counter, "PacketCounter", ItemKind::unsigned_int, 2},
    {xdi::sample_time_fine, "SampleTimeFine", ItemKind::unsigned_int, 4},
    {xdi::sample_time_coarse, "SampleTimeCoarse", ItemKind::unsigned_int, 4},
    {xdi::quaternion, "Quaternion", ItemKind::reals, 4},
    {xdi::rotation_matrix, "RotationMatrix", ItemKind::reals, 9},
    {xdi::euler_angles, "EulerAngles", ItemKind::reals, 3},
    {xdi::baro_pressure, "BaroPressure", ItemKind::unsigned_int, 4},
    {xdi::delta_v, "DeltaV", ItemKind::reals, 3},
    {xdi::acceleration, "Acceleration", ItemKind::reals, 3},
    {xdi::free_acceleration, "FreeAcceleration", ItemKind::reals, 3},
    {xdi::acceleration_hr, "AccelerationHR", ItemKind::reals, 3},
    {xdi::rate_of_turn, "RateOfTurn", ItemKind::reals, 3},
    {xdi::delta_q, "DeltaQ", ItemKind::reals, 4},
    {xdi::rate_of_turn_hr, "RateOfTurnHR", ItemKind::reals, 3},
    {xdi::magnetic_field, "MagneticField", ItemKind::reals, 3},
    {xdi::status_byte, "StatusByte", ItemKind::unsigned_int, 1},
    {xdi::status_word, "StatusWord", ItemKind::unsigned_int, 4},
}};

}  // namespace

const ItemInfo* find_item(std::uint16_t x) {
  const std::uint16_t type = xdi_type(x);
  for (const ItemInfo& info : items) {
    if (info.type == type) return &info;
  }
  return nullptr;
}

const char* xdi_name(std::uint16_t x) {
  const ItemInfo* info = find_item(x);
  return info != nullptr ? info->name : nullptr;
}

const char* to_string(Precision p) {
  switch (p) {
    case Precision::float32: return "float32";
    case Precision::fp1220: return "fp1220";
    case Precision::fp1632: return "fp1632";
    case Precision::float64: return "float64";
  }
  return "unknown";
}

const char* to_string(CoordinateFrame f) {
  switch (f) {
    case CoordinateFrame::enu: return "ENU";
    case CoordinateFrame::ned: return "NED";
    case CoordinateFrame::nwu: return "NWU";
    case CoordinateFrame::reserved: return "reserved";
  }
  return "unknown";
}

}  // namespace rimu::xbus
