#include "tools/rimuctl/jsonl.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

namespace rimu::ctl {

bool for_each_json_line(const std::string& path, const std::function<void(const nlohmann::json&)>& on_line,
                        std::string& error, std::size_t* bad_lines) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) {
      error = "cannot open " + path + ": " + std::strerror(errno);
      return false;
    }
    in = &file;
  }
  std::string line;
  while (std::getline(*in, line)) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      if (bad_lines) ++*bad_lines;
      continue;
    }
    on_line(j);
  }
  return true;
}

}  // namespace rimu::ctl
