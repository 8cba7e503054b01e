#pragma once
// What the validate() of core/rm, core/sim and core/clock still returns when the options are
// not usable: which field and why, as data. The project's one error shape is Error
// (core/expected.hpp); to_expected() turns this into it, and the checks above core/ return
// Expected<void> themselves.
//
//   std::optional<FieldError> Options::validate() const {
//     if (points == 3) return FieldError{"points", "must be 1, 2 or 4", &points};
//     if (auto bad = validate(link)) return bad->within("link");   // "link/serial/baud"
//     return std::nullopt;
//   }
//
// `member` is the address of the member at fault inside the object validated: a config
// loader finds the member's key in the file by it (config/schema.hpp Locator), so the
// struct need not know the file's names or units.
#include <cstddef>
#include <optional>

#include "core/expected.hpp"
#include <string>
#include <string_view>

namespace rimu {

struct FieldError {
  std::string field;              ///< the member's path below the struct: "points", "serial/baud"
  std::string reason;             ///< what is wrong: "must be 1, 2 or 4"
  const void* member = nullptr;   ///< the member at fault (its address); nullptr: none in particular
  std::optional<std::size_t> element{};  ///< the element at fault of a sequence member ("allow", 2)

  /// field, with "/<element>" when an element is at fault: "allow/2".
  std::string path() const {
    return element ? (field.empty() ? "" : field + "/") + std::to_string(*element) : field;
  }
  /// "<path>: <reason>" (just the reason when there is no path).
  std::string text() const {
    const std::string p = path();
    return p.empty() ? reason : p + ": " + reason;
  }
  /// The same error seen from the struct holding this one as `parent` ("serial" → "serial/baud").
  FieldError within(std::string_view parent) const {
    FieldError e = *this;
    e.field = field.empty() ? std::string(parent) : std::string(parent) + "/" + field;
    return e;
  }
};

/// The check's result in the one error shape: pointer "/<path>", the same member.
inline Expected<void> to_expected(const std::optional<FieldError>& bad) {
  if (!bad) return {};
  return Error::at(bad->member, "/" + bad->path(), bad->reason);
}

}  // namespace rimu
