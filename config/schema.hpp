#pragma once
// One JSON description per options struct, read and written by the same lines.
//
// A description is a function template over a visitor and the struct (const when writing):
//
//   template <class V, class Options> void describe(V& v, Options& o) {
//     v.number("status_period_s", o.status_period_s, NumberRange::closed(0.05, 3600));
//     v.choice("level", o.level, level_names);
//     v.object("gpio", [&](auto& g) { g.count("line", o.gpio.line, 1023u); });
//   }
//
// schema::Reader runs it over an ObjectReader (type and range errors naming the JSON
// pointer, unknown keys reported by the ObjectReader); schema::Writer runs it to build the
// effective config (what `rimud --check-config` prints and a reload diffs); schema::Locator
// runs it to find the key of a member (by its address), which is how a validate()'s
// Error (its `member`) names the key to fix. A key is one line, its name, member, range or names and
// unit written once. What a value means beyond its type and range (cross-field rules,
// address syntax) is the struct's own validate().
#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/json_reader.hpp"

namespace rimu::config::schema {

/// The names of an enumeration's values in the file, each once.
template <class E>
using Names = std::initializer_list<std::pair<std::string_view, E>>;

/// A file unit that is not the struct's: the file holds to_file(member).
struct Unit {
  double (*to_file)(double);
  double (*from_file)(double);
};

/// A check of a present value beyond its range: empty when fine, else the message.
template <class T>
using Check = std::string (*)(const T&);

/// Reads a section into its struct (the description with non-const members).
class Reader {
 public:
  explicit Reader(ObjectReader& r) : r_(r) {}
  ObjectReader& object_reader() { return r_; }

  void flag(std::string_view key, bool& v) { r_.read(key, v); }
  void text(std::string_view key, std::string& v, Check<std::string> check = nullptr) {
    r_.read(key, v);
    checked(key, v, check);
  }
  void number(std::string_view key, double& v, NumberRange range) { r_.read_number(key, v, range); }
  /// In the file as u.to_file(v); the member gets u.from_file of what the file holds.
  void scaled(std::string_view key, double& v, NumberRange range, Unit u) {
    double f = u.to_file(v);
    r_.read_number(key, f, range);
    v = u.from_file(f);
  }
  /// Milliseconds in the file (a number, whole milliseconds kept).
  void millis(std::string_view key, std::chrono::milliseconds& v, NumberRange range) {
    double t = static_cast<double>(v.count());
    r_.read_number(key, t, range);
    v = std::chrono::milliseconds(static_cast<long>(t));
  }
  /// Seconds in the file (a number), whole milliseconds in the member.
  void seconds(std::string_view key, std::chrono::milliseconds& v, NumberRange range) {
    if (!r_.has(key)) return;
    double s = 0;
    r_.read_number(key, s, range);
    v = std::chrono::milliseconds(std::llround(s * 1000.0));
  }
  template <std::signed_integral T>
  void integer(std::string_view key, T& v, T min, T max, Check<T> check = nullptr) {
    r_.read_integer(key, v, min, max);
    checked(key, v, check);
  }
  /// A number of tries, 0 … max in the file; 0 is taken as 1 (a request is sent at least once).
  void tries(std::string_view key, int& v, int max) {
    if (!r_.has(key)) return;
    r_.read_integer(key, v, 0, max);
    v = std::max(1, v);
  }
  /// A bound, 0 … max in the file; 0 means none (nullopt: forever).
  void bound(std::string_view key, std::optional<std::uint32_t>& v, std::uint32_t max) {
    if (!r_.has(key)) return;
    std::int64_t n = 0;
    r_.read_integer(key, n, std::int64_t{0}, static_cast<std::int64_t>(max));
    v = n == 0 ? std::nullopt : std::optional<std::uint32_t>(static_cast<std::uint32_t>(n));
  }
  template <std::unsigned_integral T>
  void count(std::string_view key, T& v, T max, Check<T> check = nullptr) {
    r_.read_unsigned(key, v, max);
    checked(key, v, check);
  }
  template <class E>
  void choice(std::string_view key, E& v, Names<E> names) {
    r_.read_enum(key, v, names);
  }
  /// Like choice(), the message listing the names unquoted ("expected one of a, b, got …").
  template <class E>
  void word(std::string_view key, E& v, Names<E> names) {
    const nlohmann::json* j = r_.get(key);
    if (!j) return;
    std::string s;
    r_.read(key, s);
    std::vector<std::string_view> list;
    for (const auto& n : names) {
      if (s == n.first) {
        v = n.second;
        return;
      }
      list.push_back(n.first);
    }
    not_a_word(r_.pointer_of(key), *j, list);
  }
  void strings(std::string_view key, std::vector<std::string>& v) { r_.read_strings(key, v); }
  /// An array of strings, each out of `words` (the element's pointer named).
  void words(std::string_view key, std::vector<std::string>& v, std::span<const std::string_view> allowed) {
    const nlohmann::json* j = r_.get(key);
    if (!j) return;
    r_.read_strings(key, v);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::find(allowed.begin(), allowed.end(), v[i]) == allowed.end())
        not_a_word(pointer_append(r_.pointer_of(key), std::to_string(i)), (*j)[i],
                   std::vector<std::string_view>(allowed.begin(), allowed.end()));
  }
  /// An array of at most max_len whole numbers within `range`.
  void integers(std::string_view key, std::vector<int>& v, std::size_t max_len, NumberRange range);
  /// Absent in the file: nullopt (and the key is not written).
  void optional_number(std::string_view key, std::optional<double>& v, NumberRange range) {
    if (!r_.has(key)) return;
    double x = 0;
    r_.read_number(key, x, range);
    v = x;
  }
  void optional_text(std::string_view key, std::optional<std::string>& v) {
    if (!r_.has(key)) return;
    std::string s;
    r_.read(key, s);
    v = s;
  }
  /// A nested object, described by fn(Reader&) (a generic lambda, the same for both ways).
  template <class Fn>
  void object(std::string_view key, Fn&& fn) {
    r_.read_object(key, [&](ObjectReader& o) {
      Reader sub(o);
      fn(sub);
    });
  }

 private:
  template <class T>
  void checked(std::string_view key, const T& v, Check<T> check) {
    if (check && r_.has(key)) {
      const std::string bad = check(v);
      if (!bad.empty()) throw ConfigError(r_.pointer_of(key), bad);
    }
  }
  [[noreturn]] static void not_a_word(const std::string& pointer, const nlohmann::json& j,
                                      const std::vector<std::string_view>& words);

  ObjectReader& r_;
};

/// Writes a struct as its section (the description with const members): every key.
class Writer {
 public:
  explicit Writer(nlohmann::json& j) : j_(j) {
    if (!j_.is_object()) j_ = nlohmann::json::object();
  }

  void flag(std::string_view key, const bool& v) { put(key, v); }
  template <class... Ignored>
  void text(std::string_view key, const std::string& v, Ignored&&...) { put(key, v); }
  void number(std::string_view key, const double& v, NumberRange) { put(key, v); }
  void scaled(std::string_view key, const double& v, NumberRange, Unit u) { put(key, u.to_file(v)); }
  void millis(std::string_view key, const std::chrono::milliseconds& v, NumberRange) { put(key, v.count()); }
  void seconds(std::string_view key, const std::chrono::milliseconds& v, NumberRange) {
    put(key, static_cast<double>(v.count()) / 1000.0);
  }
  void tries(std::string_view key, const int& v, int) { put(key, v); }
  void bound(std::string_view key, const std::optional<std::uint32_t>& v, std::uint32_t) { put(key, v ? *v : 0u); }
  template <class T, class... Ignored>
  void integer(std::string_view key, const T& v, Ignored&&...) { put(key, v); }
  template <class T, class... Ignored>
  void count(std::string_view key, const T& v, Ignored&&...) { put(key, v); }
  template <class E>
  void choice(std::string_view key, const E& v, Names<E> names) {
    for (const auto& n : names)
      if (n.second == v) return put(key, std::string(n.first));
    put(key, nullptr);  // a value without a name: cannot come from a file
  }
  template <class E>
  void word(std::string_view key, const E& v, Names<E> names) {
    choice(key, v, names);
  }
  void strings(std::string_view key, const std::vector<std::string>& v) { put(key, v); }
  void words(std::string_view key, const std::vector<std::string>& v, std::span<const std::string_view>) {
    put(key, v);
  }
  void integers(std::string_view key, const std::vector<int>& v, std::size_t, NumberRange) { put(key, v); }
  void optional_number(std::string_view key, const std::optional<double>& v, NumberRange) {
    if (v) put(key, *v);
  }
  void optional_text(std::string_view key, const std::optional<std::string>& v) {
    if (v) put(key, *v);
  }
  template <class Fn>
  void object(std::string_view key, Fn&& fn) {
    nlohmann::json& sub = j_[std::string(key)];
    sub = nlohmann::json::object();
    Writer w(sub);
    fn(w);
  }

 private:
  template <class T>
  void put(std::string_view key, const T& v) {
    j_[std::string(key)] = v;
  }

  nlohmann::json& j_;
};

/// Finds the key of a member by its address: the description run with the struct the
/// member lives in (const), found() is then the member's JSON pointer (nullopt: no key
/// holds it); an element of an array member is found as the array's key and its index.
/// What turns a validate()'s Error into the key to fix.
class Locator {
 public:
  explicit Locator(const void* member, std::string pointer = "") : member_(member), pointer_(std::move(pointer)) {}
  const std::optional<std::string>& found() const { return found_; }

  template <class T, class... Ignored>
  void flag(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void text(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void number(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void scaled(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void millis(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void seconds(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void tries(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void bound(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void integer(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void count(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void choice(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void word(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  void strings(std::string_view key, const std::vector<std::string>& v) { at_array(key, v); }
  void words(std::string_view key, const std::vector<std::string>& v, std::span<const std::string_view>) {
    at_array(key, v);
  }
  template <class... Ignored>
  void integers(std::string_view key, const std::vector<int>& v, Ignored&&...) { at_array(key, v); }
  template <class T, class... Ignored>
  void optional_number(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class T, class... Ignored>
  void optional_text(std::string_view key, const T& v, Ignored&&...) { at(key, &v); }
  template <class Fn>
  void object(std::string_view key, Fn&& fn) {
    if (found_) return;
    Locator sub(member_, pointer_append(pointer_, key));
    fn(sub);
    found_ = sub.found_;
  }

 private:
  void at(std::string_view key, const void* v) {
    if (!found_ && v == member_) found_ = pointer_append(pointer_, key);
  }
  template <class T>
  void at_array(std::string_view key, const std::vector<T>& v) {
    at(key, &v);
    for (std::size_t i = 0; i < v.size() && !found_; ++i)
      if (static_cast<const void*>(&v[i]) == member_) found_ = pointer_append(pointer_append(pointer_, key), std::to_string(i));
  }

  const void* member_;
  std::string pointer_;
  std::optional<std::string> found_;
};

}  // namespace rimu::config::schema
