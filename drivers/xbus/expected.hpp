#pragma once
// Decode results without exceptions or heap allocation: a value or a short reason text.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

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
  // DecodeError (carried by every successful Expected) must cost nothing to make.
  std::array<char, capacity + 1> text_;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  std::size_t size_ = 0;
};

/**
 * @brief Either a decoded value or the DecodeError that prevented it.
 *
 * A minimal stand-in for C++23 std::expected: test with `if (r)`, read with `*r` / `r->`
 * and `r.error().what()`.
 */
template <class T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}           // NOLINT: implicit by design
  Expected(DecodeError error) : error_(std::move(error)) {}  // NOLINT: implicit by design

  bool has_value() const { return value_.has_value(); }
  explicit operator bool() const { return value_.has_value(); }

  /// The value; only valid when has_value().
  const T& value() const { return *value_; }
  T& value() { return *value_; }
  const T& operator*() const { return *value_; }
  T& operator*() { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }

  /// The reason of the failure; empty when has_value().
  const DecodeError& error() const { return error_; }

 private:
  std::optional<T> value_;
  DecodeError error_;
};

}  // namespace rimu::xbus
