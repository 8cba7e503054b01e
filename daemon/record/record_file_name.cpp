#include "daemon/record/record_file_name.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

namespace rimu::record {

namespace {
constexpr std::string_view prefix = "rimu-";
constexpr std::string_view suffix = ".xbus";
constexpr std::size_t seq_digits = 8;
constexpr std::size_t stamp_chars = 16;  // 20250314T120000Z
}  // namespace

std::string record_file_name(std::uint64_t seq, std::time_t utc) {
  std::tm tm{};
  ::gmtime_r(&utc, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  return fmt::format("{}{:0{}}-{}{}", prefix, seq, seq_digits, stamp, suffix);
}

std::optional<std::uint64_t> record_file_seq(std::string_view name) {
  if (name.size() != prefix.size() + seq_digits + 1 + stamp_chars + suffix.size()) return std::nullopt;
  if (name.substr(0, prefix.size()) != prefix || name.substr(name.size() - suffix.size()) != suffix) return std::nullopt;
  const std::string_view digits = name.substr(prefix.size(), seq_digits);
  if (name[prefix.size() + seq_digits] != '-') return std::nullopt;
  std::uint64_t seq = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), seq);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return seq;
}

std::vector<std::filesystem::path> list_record_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && record_file_seq(it->path().filename().string())) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename().string() < b.filename().string(); });
  return files;
}

}  // namespace rimu::record
