#pragma once
// Reading JSON-lines files (rimud --replay output, rimu-sim --truth) for rimuctl.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace rimu::ctl {

/// Calls `on_line` for every line of `path` that parses as a JSON object; returns false
/// (with `error` set) when the file cannot be opened. Lines that do not parse are counted
/// in `bad_lines`, not fatal.
bool for_each_json_line(const std::string& path, const std::function<void(const nlohmann::json&)>& on_line,
                        std::string& error, std::size_t* bad_lines = nullptr);

}  // namespace rimu::ctl
