#pragma once
// Decode results without exceptions or heap allocation: a value or a short reason text.
#include <array>
#include <cstddef>
#include <string_view>

#include "core/expected.hpp"

namespace rimu::xbus {

/**
 * @brief Why a decode failed, as a short human-readable text.
 *
 * The text lives in a fixed buffer (longer texts are cut), so failing never allocates:
 * a stream of garbage cannot make the hot path hit the heap.
 */
class DecodeError {
 public:
  static constexpr std::size_t capacity = 119;

  DecodeError() = default;

  /// The reason, cut to `capacity` characters.
  explicit DecodeError(std::string_view text);

  /// A reason built printf-style (cut to `capacity` characters).
  [[gnu::format(printf, 1, 2)]] static DecodeError format(const char* fmt, ...);

  /// The reason text (empty for a default-constructed error).
  std::string_view what() const { return {text_.data(), size_}; }

 private:
  // Left uninitialised on purpose: only text_[0..size_) is ever read, and a default
  // DecodeError must cost nothing to make.
  std::array<char, capacity + 1> text_;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  std::size_t size_ = 0;
};

/// A decoded value or the DecodeError that prevented it: the project's Expected
/// (core/expected.hpp) with an error that never allocates. Test with `if (r)`, read with
/// `*r` / `r->` and `r.error().what()`.
template <class T>
using Expected = rimu::Expected<T, DecodeError>;

}  // namespace rimu::xbus
