#include "tools/rimu-sim/write_log.hpp"

#include <time.h>

namespace rimu::sim {
namespace {

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

WriteLog::WriteLog(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (file_ != nullptr) std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
}

WriteLog::~WriteLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void WriteLog::queued_sample(std::size_t n, std::uint32_t sample_time_fine) {
  queued_ += n;
  pending_.push_back({queued_, sample_time_fine, 'S', 0});
}

void WriteLog::queued_edge(std::size_t n, bool closed, std::uint32_t elapsed_us) {
  queued_ += n;
  pending_.push_back({queued_, elapsed_us, 'E', static_cast<std::uint8_t>(closed ? 1 : 0)});
}

void WriteLog::writing() {
  mono_ = clock_ns(CLOCK_MONOTONIC);
  real_ = clock_ns(CLOCK_REALTIME);
}

void WriteLog::written(std::size_t n) {
  written_ += n;
  if (pending_.empty() || pending_.front().end > written_ || file_ == nullptr) return;
  const auto mono = static_cast<long long>(mono_);
  const auto real = static_cast<long long>(real_);
  const auto after = static_cast<long long>(clock_ns(CLOCK_REALTIME));
  while (!pending_.empty() && pending_.front().end <= written_) {
    const Pending& p = pending_.front();
    int r = 0;
    if (p.kind == 'S') {
      r = std::fprintf(file_, "S %u %llu %lld %lld %lld\n", static_cast<unsigned>(p.ticks),
                       static_cast<unsigned long long>(p.end), mono, real, after);
    } else {
      r = std::fprintf(file_, "E %u %u %llu %lld %lld %lld\n", static_cast<unsigned>(p.level),
                       static_cast<unsigned>(p.ticks), static_cast<unsigned long long>(p.end), mono, real, after);
    }
    if (r < 0) failed_ = true;
    pending_.pop_front();
  }
}

void WriteLog::reset(bool connected) {
  pending_.clear();
  queued_ = 0;
  written_ = 0;
  if (connected && file_ != nullptr && std::fputs("C\n", file_) < 0) failed_ = true;
}

bool WriteLog::flush() {
  if (file_ != nullptr && std::fflush(file_) != 0) failed_ = true;
  return ok();
}

}  // namespace rimu::sim
