#pragma once
// Bytes into size-rotated files in one directory: a new file once the current one would
// pass `rotate_bytes`, at most `max_files` kept (the oldest recording files are deleted;
// 0 keeps all). Files are opened lazily at the first write, flushed on demand and
// fsync'ed when closed. Not thread-safe (the recorder thread owns it).
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace rimu::record {

struct RotatingFileOptions {
  std::filesystem::path directory;
  std::uint64_t rotate_bytes = 64ull << 20;
  unsigned max_files = 0;
  /// The UTC time used in file names (injectable for tests).
  std::function<std::time_t()> utc_now = [] { return std::time(nullptr); };
};

class RotatingFile {
 public:
  explicit RotatingFile(RotatingFileOptions options);
  ~RotatingFile();
  RotatingFile(const RotatingFile&) = delete;
  RotatingFile& operator=(const RotatingFile&) = delete;

  /// Appends bytes (rotating first when they would pass the size). False on an error
  /// (logged once per kind; last_error() says what), the bytes are then lost.
  bool write(std::span<const std::uint8_t> bytes);
  /// Pushes buffered bytes to the kernel.
  bool flush();
  /// Flushes, fsyncs and closes the current file (the next write opens a new one).
  void close();

  const std::filesystem::path& current_path() const { return path_; }
  std::uint64_t files_opened() const { return files_opened_; }
  std::uint64_t bytes_written() const { return bytes_written_; }
  const std::string& last_error() const { return last_error_; }

 private:
  bool open_next();
  void prune();
  void fail(const std::string& what);

  RotatingFileOptions options_;
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  std::uint64_t size_ = 0;
  std::uint64_t next_seq_ = 1;
  std::uint64_t files_opened_ = 0;
  std::uint64_t bytes_written_ = 0;
  std::string last_error_;
};

}  // namespace rimu::record
