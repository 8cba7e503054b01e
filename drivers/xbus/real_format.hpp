#pragma once
// The four number formats of MTData2 real values (XBUS.md: float32, 12.20, 16.32, float64).
#include <bit>
#include <cstdint>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {

/// Reads one big-endian value of format `p` at `data` (precision_width(p) bytes).
inline double read_real(const std::uint8_t* data, Precision p) {
  switch (p) {
    case Precision::float32: return static_cast<double>(std::bit_cast<float>(load_be32(data)));
    case Precision::fp1220:
      return static_cast<double>(static_cast<std::int32_t>(load_be32(data))) * 0x1p-20;
    case Precision::fp1632: {
      // 4-byte fraction, then the 2-byte signed integer part: value = int + frac / 2^32.
      const auto frac = load_be32(data);
      const auto whole = static_cast<std::int16_t>(load_be16(data + 4));
      const std::int64_t fixed = (std::int64_t{whole} * 4294967296LL) + std::int64_t{frac};
      return static_cast<double>(fixed) * 0x1p-32;
    }
    case Precision::float64: return std::bit_cast<double>(load_be64(data));
  }
  return 0.0;
}

/**
 * @brief Writes `v` in format `p` at `out` (precision_width(p) bytes).
 *
 * Fixed-point formats round to nearest and saturate at their range (±2048 for 12.20,
 * ±32768 for 16.32); NaN becomes 0 in them.
 */
void write_real(double v, Precision p, std::uint8_t* out);

}  // namespace rimu::xbus
