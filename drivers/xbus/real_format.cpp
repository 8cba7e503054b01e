#include "drivers/xbus/real_format.hpp"

#include <cmath>

namespace rimu::xbus {
namespace {

/// round(v * 2^frac_bits) clamped to [lo, hi]; NaN -> 0.
std::int64_t to_fixed(double v, int frac_bits, std::int64_t lo, std::int64_t hi) {
  if (std::isnan(v)) return 0;
  const double scaled = std::nearbyint(std::ldexp(v, frac_bits));
  if (scaled <= static_cast<double>(lo)) return lo;
  if (scaled >= static_cast<double>(hi)) return hi;
  return static_cast<std::int64_t>(scaled);
}

}  // namespace

void write_real(double v, Precision p, std::uint8_t* out) {
  switch (p) {
    case Precision::float32: store_be32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v))); return;
    case Precision::fp1220: {
      const auto fixed = to_fixed(v, 20, INT32_MIN, INT32_MAX);
      store_be32(out, static_cast<std::uint32_t>(static_cast<std::int32_t>(fixed)));
      return;
    }
    case Precision::fp1632: {
      constexpr std::int64_t lo = -(std::int64_t{1} << 47);
      constexpr std::int64_t hi = (std::int64_t{1} << 47) - 1;
      const auto fixed = to_fixed(v, 32, lo, hi);
      store_be32(out, static_cast<std::uint32_t>(fixed & 0xFFFFFFFF));
      store_be16(out + 4, static_cast<std::uint16_t>((fixed >> 32) & 0xFFFF));
      return;
    }
    case Precision::float64: store_be64(out, std::bit_cast<std::uint64_t>(v)); return;
  }
}

}  // namespace rimu::xbus
