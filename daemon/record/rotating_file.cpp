#include "daemon/record/rotating_file.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "daemon/record/record_file_name.hpp"

namespace rimu::record {

RotatingFile::RotatingFile(RotatingFileOptions options) : options_(std::move(options)) {
  for (const auto& p : list_record_files(options_.directory)) {
    const auto seq = record_file_seq(p.filename().string());
    if (seq && *seq >= next_seq_) next_seq_ = *seq + 1;
  }
}

RotatingFile::~RotatingFile() { close(); }

void RotatingFile::fail(const std::string& what) {
  if (what != last_error_) spdlog::error("recorder: {}", what);
  last_error_ = what;
}

bool RotatingFile::open_next() {
  close();
  std::error_code ec;
  std::filesystem::create_directories(options_.directory, ec);
  if (ec) {
    fail("cannot create " + options_.directory.string() + ": " + ec.message() +
         " — check record.directory and its permissions");
    return false;
  }
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::filesystem::path p = options_.directory / record_file_name(next_seq_++, options_.utc_now());
    // "x": never overwrite a file that is already there.
    std::FILE* f = std::fopen(p.c_str(), "wbx");
    if (f) {
      file_ = f;
      path_ = p;
      size_ = 0;
      ++files_opened_;
      std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
      spdlog::info("recorder: writing {}", p.string());
      prune();
      return true;
    }
    if (errno != EEXIST) {
      fail("cannot create " + p.string() + ": " + std::strerror(errno) + " — check record.directory");
      return false;
    }
  }
  fail("cannot find a free file name in " + options_.directory.string());
  return false;
}

void RotatingFile::prune() {
  if (options_.max_files == 0) return;
  std::vector<std::filesystem::path> files = list_record_files(options_.directory);
  std::size_t n = files.size();
  for (const auto& p : files) {
    if (n <= options_.max_files) break;
    if (p == path_) continue;
    std::error_code ec;
    if (std::filesystem::remove(p, ec)) {
      spdlog::info("recorder: removed {} (record.max_files {})", p.string(), options_.max_files);
      --n;
    }
  }
}

bool RotatingFile::write(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return true;
  if (file_ && size_ > 0 && size_ + bytes.size() > options_.rotate_bytes) close();
  if (!file_ && !open_next()) return false;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    fail("writing " + path_.string() + " failed: " + std::strerror(errno));
    close();
    return false;
  }
  size_ += bytes.size();
  bytes_written_ += bytes.size();
  return true;
}

bool RotatingFile::flush() {
  if (!file_) return true;
  if (std::fflush(file_) != 0) {
    fail("flushing " + path_.string() + " failed: " + std::strerror(errno));
    return false;
  }
  return true;
}

void RotatingFile::close() {
  if (!file_) return;
  std::fflush(file_);
  ::fsync(::fileno(file_));
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace rimu::record
