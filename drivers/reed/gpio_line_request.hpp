#pragma once
// The GPIO character device (uAPI v2) side of the GPIO reed source: which line to ask for
// and how, as a pure request builder, and the thin ioctl layer that asks the kernel.
#include <linux/gpio.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rimu::reed {

/// Line bias (the reed switch to ground with a pull-up is the usual wiring).
enum class GpioBias { as_is, pull_up, pull_down, disabled };
/// The clock the kernel stamps events with. Keep monotonic unless every host time in
/// the pipeline is realtime.
enum class GpioEventClock { monotonic, realtime };

const char* to_string(GpioBias bias);
std::optional<GpioBias> parse_gpio_bias(std::string_view text);  ///< "as-is" | "pull-up" | "pull-down" | "disabled"

/// Options of the GPIO reed source (config section reed.gpio).
struct GpioOptions {
  /// The chip: "/dev/gpiochip0", or just "gpiochip0" (taken under /dev).
  std::string chip = "/dev/gpiochip0";
  /// The line's offset on the chip (gpioinfo lists them).
  std::uint32_t line = 0;
  /// The line is low while the switch is closed (switch to ground with a pull-up).
  bool active_low = false;
  GpioBias bias = GpioBias::as_is;
  /// Kernel debounce period [µs]; 0 = none.
  std::uint32_t debounce_us = 0;
  /// The kernel stamps a debounced edge when the period has passed; subtract it again.
  bool compensate_debounce = true;
  GpioEventClock event_clock = GpioEventClock::monotonic;
  /// Events the kernel should buffer (0: its default of 16 per line).
  std::uint32_t event_buffer_size = 64;
  /// The consumer label the kernel shows in gpioinfo.
  std::string consumer = "rimud";
};


/// The chip path ("gpiochip0" → "/dev/gpiochip0").
std::string chip_path(const GpioOptions& options);

/// The line request for GPIO_V2_GET_LINE_IOCTL: one line, INPUT | EDGE_RISING |
/// EDGE_FALLING, the event clock (REALTIME flag or the default monotonic), ACTIVE_LOW and
/// bias as configured, and a GPIO_V2_LINE_ATTR_ID_DEBOUNCE attribute for the line when
/// debounce_us > 0. Pure.
gpio_v2_line_request build_line_request(const GpioOptions& options);

/// An open line request (RAII over the request fd the kernel returns).
class GpioLineRequest {
 public:
  /// Opens the chip and requests the line. Throws std::system_error whose what() says
  /// what failed and what to check (missing chip, permissions, line busy, bad offset).
  explicit GpioLineRequest(const GpioOptions& options);
  ~GpioLineRequest();
  GpioLineRequest(GpioLineRequest&& other) noexcept;
  GpioLineRequest& operator=(GpioLineRequest&& other) noexcept;
  GpioLineRequest(const GpioLineRequest&) = delete;
  GpioLineRequest& operator=(const GpioLineRequest&) = delete;

  /// The request fd: read() yields struct gpio_v2_line_event records.
  int fd() const { return fd_; }
  /// Gives up ownership of the fd.
  int release();

 private:
  int fd_ = -1;
};

}  // namespace rimu::reed
