#pragma once
// The amplification rule of the control socket: no reply is larger than 4× the request
// that caused it, except `status`. A reply that does not fit is shortened (its optional
// fields dropped) or not sent at all.
#include <cstddef>
#include <initializer_list>
#include <string>

namespace rimu::publish {

inline constexpr std::size_t reply_factor = 4;

/// True when a reply of `reply_bytes` may answer a request of `request_bytes`.
constexpr bool reply_fits(std::size_t reply_bytes, std::size_t request_bytes) {
  return reply_bytes <= reply_factor * request_bytes;
}

/// The first candidate (longest first, by convention) that fits; "" when none does.
std::string first_fitting(std::initializer_list<std::string> candidates, std::size_t request_bytes);

}  // namespace rimu::publish
