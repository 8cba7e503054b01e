#include "drivers/reed/gpio_reed_source.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace rimu::reed {
namespace {

std::int64_t shift_for(const GpioOptions& o) {
  return o.compensate_debounce ? -static_cast<std::int64_t>(o.debounce_us) * 1000 : 0;
}

}  // namespace

GpioReedSource::GpioReedSource(const GpioOptions& options, ReedCallbacks callbacks)
    : GpioReedSource(GpioLineRequest(options).release(), options.line, shift_for(options), std::move(callbacks)) {}

GpioReedSource::GpioReedSource(int request_fd, std::uint32_t line, std::int64_t timestamp_shift_ns,
                               ReedCallbacks callbacks)
    : fd_(request_fd), decoder_(line, timestamp_shift_ns), callbacks_(std::move(callbacks)) {
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    const int err = errno;
    ::close(fd_);
    throw std::system_error(err, std::generic_category(), "eventfd");
  }
  thread_ = std::thread([this] { run(); });
}

GpioReedSource::~GpioReedSource() { stop(); }

void GpioReedSource::stop() {
  if (thread_.joinable()) {
    stopping_ = true;
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
    thread_.join();
  }
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (wake_fd_ >= 0) {
    ::close(wake_fd_);
    wake_fd_ = -1;
  }
}

GpioDecoderStats GpioReedSource::stats() const { return decoder_.stats(); }

void GpioReedSource::run() {
  // Room for a burst of records; reads of a line request return whole records.
  std::array<std::byte, 16 * GpioEventDecoder::record_size> buffer{};
  while (!stopping_.load()) {
    std::array<pollfd, 2> fds{{{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}}};
    const int rc = ::poll(fds.data(), fds.size(), -1);
    if (rc < 0) {
      if (errno == EINTR) continue;
      if (callbacks_.on_error) callbacks_.on_error(std::string("GPIO reed source: poll failed: ") + std::strerror(errno));
      return;
    }
    if ((fds[1].revents & POLLIN) != 0 || stopping_.load()) return;
    if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) {
      decoder_.feed(std::span<const std::byte>(buffer.data(), static_cast<std::size_t>(n)), callbacks_.on_edge);
      continue;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (callbacks_.on_error) {
      callbacks_.on_error(n == 0 ? std::string("GPIO reed source: the line request was closed")
                                 : std::string("GPIO reed source: read failed: ") + std::strerror(errno) +
                                       " \u2014 was the GPIO chip removed?");
    }
    return;
  }
}

}  // namespace rimu::reed
