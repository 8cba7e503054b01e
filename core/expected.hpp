#pragma once
// The project's one result type: a value or the Error that prevented it (C++23's
// std::expected, which GCC 12 lacks; the same names, so the switch is a rename).
//
//   Expected<Cidr> parse(std::string_view s);          if (!r) print(r.error().text());
//   Expected<void> validate(const Options& o);          a check: nothing, or why not
//
// Error says what kind of failure it was (a program picks its exit status by the kind,
// never by the text), where (the JSON pointer of the value at fault in the config or
// request, "" for the whole input) and what to fix. A hot path that must not allocate
// uses its own error type: Expected<T, xbus::DecodeError>.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace rimu {

enum class ErrorKind {
  invalid,     ///< a value is not usable (its pointer names it)
  unreadable,  ///< a file cannot be opened or read
  syntax,      ///< an input is not well-formed (JSON syntax)
  unavailable  ///< a device, host or port cannot be used now (it may come back)
};

struct Error {
  ErrorKind kind = ErrorKind::invalid;
  std::string pointer;  ///< e.g. "/device/serial/baud"; "" the whole input
  std::string message;  ///< what is wrong and what to fix: "must be 1, 2 or 4"
  /// "<pointer>: <message>" (just the message without a pointer).
  std::string text() const { return pointer.empty() ? message : pointer + ": " + message; }
};

template <class T, class E = Error>
class Expected {
 public:
  Expected(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit by design
  Expected(E error) : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT: implicit by design
  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }
  const T& value() const { return std::get<0>(v_); }
  T& value() { return std::get<0>(v_); }
  const T& operator*() const { return value(); }
  T& operator*() { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const E& error() const { return std::get<1>(v_); }  ///< only when !has_value()

 private:
  std::variant<T, E> v_;
};

/// A check's result: nothing, or the Error.
template <class E>
class Expected<void, E> {
 public:
  Expected() = default;
  Expected(E error) : error_(std::move(error)) {}  // NOLINT: implicit by design
  bool has_value() const { return !error_; }
  explicit operator bool() const { return has_value(); }
  const E& error() const { return *error_; }  ///< only when !has_value()

 private:
  std::optional<E> error_;
};

}  // namespace rimu
