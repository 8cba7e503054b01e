#include "drivers/reed/gpio_line_request.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace rimu::reed {

const char* to_string(GpioBias bias) {
  switch (bias) {
    case GpioBias::as_is: return "as-is";
    case GpioBias::pull_up: return "pull-up";
    case GpioBias::pull_down: return "pull-down";
    case GpioBias::disabled: return "disabled";
  }
  return "?";
}

std::optional<GpioBias> parse_gpio_bias(std::string_view text) {
  if (text == "as-is") return GpioBias::as_is;
  if (text == "pull-up") return GpioBias::pull_up;
  if (text == "pull-down") return GpioBias::pull_down;
  if (text == "disabled") return GpioBias::disabled;
  return std::nullopt;
}

std::string chip_path(const GpioOptions& o) {
  if (o.chip.find('/') == std::string::npos) return "/dev/" + o.chip;
  return o.chip;
}

gpio_v2_line_request build_line_request(const GpioOptions& o) {
  gpio_v2_line_request req;
  std::memset(&req, 0, sizeof req);  // padding must be zero
  req.offsets[0] = o.line;
  req.num_lines = 1;
  std::strncpy(req.consumer, o.consumer.c_str(), sizeof req.consumer - 1);
  req.event_buffer_size = o.event_buffer_size;
  std::uint64_t flags = GPIO_V2_LINE_FLAG_INPUT | GPIO_V2_LINE_FLAG_EDGE_RISING | GPIO_V2_LINE_FLAG_EDGE_FALLING;
  if (o.active_low) flags |= GPIO_V2_LINE_FLAG_ACTIVE_LOW;
  if (o.event_clock == GpioEventClock::realtime) flags |= GPIO_V2_LINE_FLAG_EVENT_CLOCK_REALTIME;
  switch (o.bias) {
    case GpioBias::as_is: break;
    case GpioBias::pull_up: flags |= GPIO_V2_LINE_FLAG_BIAS_PULL_UP; break;
    case GpioBias::pull_down: flags |= GPIO_V2_LINE_FLAG_BIAS_PULL_DOWN; break;
    case GpioBias::disabled: flags |= GPIO_V2_LINE_FLAG_BIAS_DISABLED; break;
  }
  req.config.flags = flags;
  if (o.debounce_us > 0) {
    gpio_v2_line_config_attribute& a = req.config.attrs[0];
    a.attr.id = GPIO_V2_LINE_ATTR_ID_DEBOUNCE;
    a.attr.debounce_period_us = o.debounce_us;
    a.mask = 1;  // bit 0 = offsets[0]
    req.config.num_attrs = 1;
  }
  return req;
}

namespace {

[[noreturn]] void fail(int err, const std::string& what) {
  throw std::system_error(err, std::generic_category(), what);
}

}  // namespace

GpioLineRequest::GpioLineRequest(const GpioOptions& o) {
  const std::string path = chip_path(o);
  const int chip = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (chip < 0) {
    const int err = errno;
    std::string hint;
    if (err == ENOENT) hint = " \u2014 is this the right chip (ls /dev/gpiochip*, gpiodetect)?";
    if (err == EACCES || err == EPERM) {
      hint = " \u2014 may this user open it (ls -l; a udev rule giving its group access, "
             "DeviceAllow=char-gpiochip in the unit)?";
    }
    fail(err, "cannot open GPIO chip " + path + hint);
  }
  gpio_v2_line_request req = build_line_request(o);
  const int rc = ::ioctl(chip, GPIO_V2_GET_LINE_IOCTL, &req);
  const int err = errno;
  ::close(chip);  // the request fd lives on without the chip fd
  if (rc != 0) {
    std::string hint;
    if (err == EBUSY) hint = " \u2014 another consumer holds the line (gpioinfo shows who)";
    if (err == EINVAL) {
      hint = " \u2014 is the offset on this chip (gpioinfo), and does the chip support edge events"
             " and the bias/debounce asked for?";
    }
    if (err == ENOTTY) hint = " \u2014 the kernel is older than 5.10 (no GPIO uAPI v2) or this is not a GPIO chip";
    fail(err, "cannot request line " + std::to_string(o.line) + " of " + path + hint);
  }
  fd_ = req.fd;
}

GpioLineRequest::~GpioLineRequest() {
  if (fd_ >= 0) ::close(fd_);
}

GpioLineRequest::GpioLineRequest(GpioLineRequest&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

GpioLineRequest& GpioLineRequest::operator=(GpioLineRequest&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

int GpioLineRequest::release() { return std::exchange(fd_, -1); }

}  // namespace rimu::reed
