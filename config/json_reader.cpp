#include "config/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace rimu::config {
namespace {

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

const nlohmann::json& empty_object() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

std::string type_name(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "object";
    case nlohmann::json::value_t::array: return "array";
    case nlohmann::json::value_t::string: return "string";
    case nlohmann::json::value_t::boolean: return "boolean";
    default: return "number";
  }
}

/// nlohmann's parse_error text without its "[json.exception…] parse error at line L, column C: ".
std::string parse_reason(const std::string& what) {
  const std::size_t col = what.find("column ");
  if (col != std::string::npos) {
    const std::size_t colon = what.find(": ", col);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const std::size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

}  // namespace

// ---- ConfigError -----------------------------------------------------------------------

ConfigError::ConfigError(std::string pointer_, std::string message_, ErrorKind kind_)
    : ConfigError(Error{kind_, std::move(pointer_), std::move(message_)}) {}

ConfigError::ConfigError(Error e) : std::runtime_error(e.text()), Error(std::move(e)) {}

// ---- documents -------------------------------------------------------------------------

nlohmann::json parse_json_with_comments(std::string_view text, std::string_view source) {
  try {
    return nlohmann::json::parse(text.begin(), text.end(), nullptr, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based: the byte where parsing stopped.
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw ConfigError("", std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column) +
                              ": " + parse_reason(e.what()), ErrorKind::syntax);
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double (1E400) is out_of_range.406, which has no position.
    throw ConfigError("", std::string(source) + ": " + parse_reason(e.what()), ErrorKind::syntax);
  }
}

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

std::string pointer_append(std::string_view base, std::string_view key) {
  // nlohmann's RFC 6901 escaping of the reference token (~ → ~0, / → ~1)
  return std::string(base) + (nlohmann::json::json_pointer() / std::string(key)).to_string();
}

std::string describe(const nlohmann::json& value) {
  std::string s = value.dump();
  constexpr std::size_t max_len = 40;
  if (s.size() > max_len) s = s.substr(0, max_len - 3) + "...";
  return s;
}

Expected<void> apply_set(nlohmann::json& doc, std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return Error{ErrorKind::syntax, "", "--set expects KEY=VALUE, got \"" + std::string(text) + "\""};
  }
  const std::string_view key = text.substr(0, eq);
  const std::string_view value_text = text.substr(eq + 1);

  std::vector<std::string> segments;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    const std::string_view seg = key.substr(start, dot == std::string_view::npos ? key.npos : dot - start);
    if (seg.empty()) return Error{ErrorKind::syntax, "", "--set: empty segment in key \"" + std::string(key) + "\""};
    segments.emplace_back(seg);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }

  nlohmann::json value = nlohmann::json::parse(value_text.begin(), value_text.end(), nullptr, false);
  if (value.is_discarded()) value = std::string(value_text);

  if (doc.is_null()) doc = nlohmann::json::object();
  nlohmann::json* node = &doc;
  std::string pointer;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& seg = segments[i];
    const bool last = i + 1 == segments.size();
    if (node->is_object()) {
      pointer = pointer_append(pointer, seg);
      if (last) {
        (*node)[seg] = value;
        return {};
      }
      nlohmann::json& child = (*node)[seg];
      if (child.is_null()) child = nlohmann::json::object();
      node = &child;
    } else if (node->is_array()) {
      const bool numeric = std::all_of(seg.begin(), seg.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!numeric || seg.size() > 9 || std::stoul(seg) >= node->size()) {
        return Error{ErrorKind::invalid, pointer,
                     "no element \"" + seg + "\" in this array of " + std::to_string(node->size())};
      }
      pointer = pointer_append(pointer, seg);
      nlohmann::json& child = (*node)[std::stoul(seg)];
      if (last) {
        child = value;
        return {};
      }
      node = &child;
    } else {
      return Error{ErrorKind::invalid, pointer,
                   "cannot set \"" + seg + "\" inside a " + type_name(*node) + " (" + describe(*node) + ")"};
    }
  }
  return {};  // not reached: the last segment returns
}

// ---- NumberRange -----------------------------------------------------------------------

bool NumberRange::contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string NumberRange::to_string() const {
  return std::string(min_exclusive || std::isinf(min) ? "(" : "[") + format_number(min) + ", " +
         format_number(max) + (max_exclusive || std::isinf(max) ? ")" : "]");
}

// ---- ObjectReader ----------------------------------------------------------------------

ObjectReader::ObjectReader(const nlohmann::json& value, std::string pointer)
    : obj_(value), pointer_(std::move(pointer)) {
  if (!obj_.is_object()) throw_type(pointer_, "object", obj_);
}

void ObjectReader::throw_type(const std::string& pointer, std::string_view expected, const nlohmann::json& got) {
  const std::string msg = "expected " + std::string(expected) + ", got " + describe(got);
  throw ConfigError(pointer, pointer.empty() ? "top level: " + msg : msg);
}

bool ObjectReader::has(std::string_view key) { return get(key) != nullptr; }

const nlohmann::json* ObjectReader::get(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  const auto it = obj_.find(key);
  return it == obj_.end() ? nullptr : &*it;
}

void ObjectReader::read(std::string_view key, bool& out) {
  if (const nlohmann::json* v = get(key)) {
    if (!v->is_boolean()) throw_type(pointer_of(key), "boolean", *v);
    out = v->get<bool>();
  }
}

void ObjectReader::read(std::string_view key, std::string& out) {
  if (const nlohmann::json* v = get(key)) {
    if (!v->is_string()) throw_type(pointer_of(key), "string", *v);
    out = v->get<std::string>();
  }
}

void ObjectReader::read_number(std::string_view key, double& out, NumberRange range) {
  if (const nlohmann::json* v = get(key)) out = number_value(*v, pointer_of(key), range);
}

double ObjectReader::number_value(const nlohmann::json& v, const std::string& p, const NumberRange& r) {
  if (!v.is_number()) throw_type(p, "number", v);
  const double x = v.get<double>();
  if (!r.contains(x)) throw ConfigError(p, format_number(x) + " is out of range " + r.to_string());
  return x;
}

std::int64_t ObjectReader::integer_value(const nlohmann::json& v, const std::string& p, std::int64_t min,
                                         std::int64_t max) {
  std::int64_t x = 0;
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw ConfigError(p, describe(v) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    x = static_cast<std::int64_t>(u);
  } else if (v.is_number_integer()) {
    x = v.get<std::int64_t>();
  } else if (v.is_number_float() && std::trunc(v.get<double>()) == v.get<double>() &&
             std::abs(v.get<double>()) < 9.0e15) {
    x = static_cast<std::int64_t>(v.get<double>());
  } else {
    throw_type(p, "integer", v);
  }
  if (x < min || x > max) {
    throw ConfigError(p, std::to_string(x) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return x;
}

std::uint64_t ObjectReader::unsigned_value(const nlohmann::json& v, const std::string& p, std::uint64_t max) {
  std::uint64_t x = 0;
  if (v.is_number_unsigned()) {
    x = v.get<std::uint64_t>();
  } else if (v.is_number_float() && v.get<double>() >= 0.0 && std::trunc(v.get<double>()) == v.get<double>() &&
             v.get<double>() < 9.0e15) {
    x = static_cast<std::uint64_t>(v.get<double>());
  } else {
    throw_type(p, "unsigned integer", v);
  }
  if (x > max) throw ConfigError(p, std::to_string(x) + " is out of range [0, " + std::to_string(max) + "]");
  return x;
}

std::size_t ObjectReader::enum_index(const nlohmann::json& v, const std::string& p,
                                     const std::vector<std::string_view>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", \"" : "\"") + std::string(names[i]) + "\"";
  if (!v.is_string()) throw_type(p, "one of " + list, v);
  const std::string& s = v.get_ref<const std::string&>();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (s == names[i]) return i;
  }
  throw_type(p, "one of " + list, v);
}

void ObjectReader::numbers_value(const nlohmann::json& v, const std::string& p, std::size_t min_len,
                                 std::size_t max_len, const NumberRange& r, std::vector<double>& out,
                                 bool scalar_ok) {
  if (!v.is_array()) {
    throw_type(p, scalar_ok ? "number or array of numbers" : "array of numbers", v);
  }
  if (v.size() < min_len || v.size() > max_len) {
    const std::string want = min_len == max_len ? std::to_string(min_len)
                                                : std::to_string(min_len) + " to " + std::to_string(max_len);
    throw ConfigError(p, "expected " + want + " numbers, got " + std::to_string(v.size()));
  }
  out.clear();
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number_value(v[i], pointer_append(p, std::to_string(i)), r));
}

void ObjectReader::read_numbers(std::string_view key, std::vector<double>& out, std::size_t min_len,
                                std::size_t max_len, NumberRange range) {
  if (const nlohmann::json* v = get(key)) {
    std::vector<double> tmp;
    numbers_value(*v, pointer_of(key), min_len, max_len, range, tmp, false);
    out = std::move(tmp);
  }
}

void ObjectReader::read_strings(std::string_view key, std::vector<std::string>& out) {
  const nlohmann::json* v = get(key);
  if (!v) return;
  const std::string p = pointer_of(key);
  if (!v->is_array()) throw_type(p, "array of strings", *v);
  std::vector<std::string> tmp;
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) throw_type(pointer_append(p, std::to_string(i)), "string", (*v)[i]);
    tmp.push_back((*v)[i].get<std::string>());
  }
  out = std::move(tmp);
}

void ObjectReader::read_object(std::string_view key, const std::function<void(ObjectReader&)>& fn) {
  const nlohmann::json* v = get(key);
  ObjectReader r(v ? *v : empty_object(), pointer_of(key));
  fn(r);
  r.finish();
}

void ObjectReader::finish() const {
  for (auto it = obj_.begin(); it != obj_.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
    std::string list;
    for (std::size_t i = 0; i < known_.size(); ++i) list += (i ? ", " : "") + known_[i];
    throw ConfigError(pointer_of(it.key()),
                      known_.empty() ? "unknown key (this object takes none)" : "unknown key (known: " + list + ")");
  }
}

}  // namespace rimu::config
