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
//
// An options struct's validate() names the member at fault in the struct's own terms,
// pointer "/serial/baud" (within() adds the parent's name) and its address in `member`: a
// config loader finds the member's key in the file by it (config/schema.hpp Locator), so
// the struct need not know the file's names or units:
//
//   Expected<void> validate(const Options& o) {
//     if (o.points == 3) return Error::at(&o.points, "/points", "must be 1, 2 or 4");
//     if (auto ok = validate(o.link); !ok) return ok.error().within("link");
//     return {};
//   }
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace rimu {

enum class ErrorKind {
  invalid,     ///< a value is not usable (its pointer names it)
  unreadable,  ///< a file cannot be opened or read
  syntax,      ///< an input is not well-formed (JSON syntax, a --set that is not KEY=VALUE)
  unavailable  ///< a device, host or port cannot be used now (it may come back)
};

struct Error {
  ErrorKind kind = ErrorKind::invalid;
  std::string pointer;  ///< e.g. "/device/serial/baud"; "" the whole input
  std::string message;  ///< what is wrong and what to fix: "must be 1, 2 or 4"
  /// The value at fault (its address: a member, or an element of a sequence member) in the
  /// struct a validate() checked; nullptr: none in particular, or not from a validate().
  const void* member = nullptr;

  /// A validate()'s rejection of one value (kind invalid).
  static Error at(const void* member, std::string pointer, std::string message) {
    return Error{ErrorKind::invalid, std::move(pointer), std::move(message), member};
  }
  /// "<pointer>: <message>" (just the message without a pointer).
  std::string text() const { return pointer.empty() ? message : pointer + ": " + message; }
  /// The same error seen from the struct holding this one as `parent`: "/baud" → "/serial/baud".
  Error within(std::string_view parent) const {
    Error e = *this;
    e.pointer.assign(1, '/').append(parent).append(pointer);
    return e;
  }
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
