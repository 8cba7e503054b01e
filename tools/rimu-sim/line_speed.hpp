#pragma once
// The baud rate of a tty's termios (termios2: any rate, B-constant or BOTHER). On a
// pseudo-terminal the rate carries no bytes any slower; it only says which rate the reader
// believes the line runs at. In its own source file: <asm/termbits.h> clashes with <termios.h>.
#include <cstdint>

namespace rimu::sim {

/// The output speed set on `fd` (TCGETS2 c_ospeed); 0 when it cannot be read.
std::uint32_t read_line_speed(int fd);

/// Sets input and output speed of `fd` to `baud` (BOTHER), the rest untouched; false on failure.
bool write_line_speed(int fd, std::uint32_t baud);

}  // namespace rimu::sim
