#include "drivers/transport/bluetooth_address.hpp"

#include <string>

namespace rimu::transport {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Expected<BdAddr> parse_bdaddr(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return Error{ErrorKind::invalid, "",
                 "bad Bluetooth address \"" + std::string(text) + "\": " + why +
                     " (expected six hex pairs like 00:11:22:33:44:55)"};
  };
  if (text.size() != 17) {
    return bad("length " + std::to_string(text.size()) + ", not 17");
  }
  BdAddr address;
  for (std::size_t i = 0; i < 6; ++i) {
    const std::size_t at = i * 3;
    const int hi = hex_value(text[at]);
    const int lo = hex_value(text[at + 1]);
    if (hi < 0 || lo < 0) {
      std::string why(1, '\'');  // appended, not "'" + …: GCC 12 warns a false -Wrestrict there
      why.append(text.substr(at, 2)).append("' is not a hex byte");
      return bad(why);
    }
    if (i < 5 && text[at + 2] != ':') {
      return bad("separator '" + std::string(1, text[at + 2]) + "' is not ':'");
    }
    // The first pair in the text is the most significant byte, stored last.
    address.b[5 - i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return address;
}

std::string to_string(const BdAddr& address) {
  static constexpr char digits[] = "0123456789ABCDEF";
  std::string text;
  text.reserve(17);
  for (std::size_t i = 0; i < 6; ++i) {
    const std::uint8_t byte = address.b[5 - i];
    if (i > 0) text += ':';
    text += digits[byte >> 4];
    text += digits[byte & 0x0F];
  }
  return text;
}

SockaddrRc make_sockaddr_rc(const BdAddr& address, std::uint8_t channel) {
  SockaddrRc sa;
  sa.rc_family = af_bluetooth;
  sa.rc_bdaddr = address;
  sa.rc_channel = channel;
  return sa;
}

}  // namespace rimu::transport
