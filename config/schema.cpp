#include "config/schema.hpp"

#include <cmath>

namespace rimu::config::schema {

void Reader::integers(std::string_view key, std::vector<int>& v, std::size_t max_len, NumberRange range) {
  const nlohmann::json* j = r_.get(key);
  if (!j) return;
  std::vector<double> xs;
  r_.read_numbers(key, xs, 0, max_len, range);
  v.clear();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (xs[i] != std::floor(xs[i]))
      throw ConfigError(pointer_append(r_.pointer_of(key), std::to_string(i)),
                        "expected unsigned integer, got " + describe((*j)[i]));
    v.push_back(static_cast<int>(xs[i]));
  }
}

void Reader::not_a_word(const std::string& pointer, const nlohmann::json& j,
                        const std::vector<std::string_view>& words) {
  std::string list;
  for (const std::string_view w : words) list += (list.empty() ? "" : ", ") + std::string(w);
  throw ConfigError(pointer, "expected one of " + list + ", got " + describe(j));
}

}  // namespace rimu::config::schema
