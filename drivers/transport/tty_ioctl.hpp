#pragma once
// The Linux tty ioctls that <termios.h> cannot express: arbitrary baud rates through
// termios2/BOTHER (TCSETS2) and the serial driver's low-latency flag (TIOCSSERIAL).
// Kept in their own source file because <asm/termbits.h> clashes with <termios.h>.

namespace rimu::transport::tty {

/// Sets input and output speed to `baud` with BOTHER via TCGETS2/TCSETS2, leaving the
/// other settings untouched. Returns 0 or an errno value.
int set_custom_baud(int fd, unsigned baud);

/// The output speed the driver reports (TCGETS2 c_ospeed), or 0 when it cannot be read.
unsigned read_baud(int fd);

/// Outcome of set_low_latency.
enum class LowLatency { set, unsupported, failed };

/// Sets ASYNC_LOW_LATENCY via TIOCGSERIAL/TIOCSSERIAL. `unsupported` when the driver has
/// no serial_struct (ENOTTY/EINVAL: a pseudo-terminal, CDC-ACM, RFCOMM TTY); `failed`
/// (errno in *err) for other errors.
LowLatency set_low_latency(int fd, int* err);

}  // namespace rimu::transport::tty
