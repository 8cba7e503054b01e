#pragma once
// Integer division rounding toward −∞ (C++'s / truncates toward 0): the turn of a control
// point, ⌊p / magnets⌋, for negative positions too (a platform turning backwards).
#include <cstdint>

namespace rimu {

/// ⌊a / b⌋ for b ≠ 0.
constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

}  // namespace rimu
