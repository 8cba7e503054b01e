#include "drivers/reed/modem_line.hpp"

#include <sys/ioctl.h>

#include <cctype>

namespace rimu::reed {

const char* to_string(ModemLine line) {
  switch (line) {
    case ModemLine::cts: return "cts";
    case ModemLine::dsr: return "dsr";
    case ModemLine::dcd: return "dcd";
    case ModemLine::ri: return "ri";
  }
  return "?";
}

std::optional<ModemLine> parse_modem_line(std::string_view text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "cts") return ModemLine::cts;
  if (lower == "dsr") return ModemLine::dsr;
  if (lower == "dcd" || lower == "cd") return ModemLine::dcd;
  if (lower == "ri" || lower == "rng") return ModemLine::ri;
  return std::nullopt;
}

int modem_line_bit(ModemLine line) {
  switch (line) {
    case ModemLine::cts: return TIOCM_CTS;
    case ModemLine::dsr: return TIOCM_DSR;
    case ModemLine::dcd: return TIOCM_CD;
    case ModemLine::ri: return TIOCM_RI;
  }
  return 0;
}

}  // namespace rimu::reed
