#pragma once
// Bluetooth device addresses and the RFCOMM socket address, defined here so that rimu
// needs no libbluetooth: the kernel ABI is small and stable.
#include "core/expected.hpp"

#include <sys/socket.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rimu::transport {

/// AF_BLUETOOTH and BTPROTO_RFCOMM from the kernel's bluetooth headers.
inline constexpr int af_bluetooth = 31;
inline constexpr int btproto_rfcomm = 3;

/// A BD_ADDR in the kernel's (little-endian) byte order: the text "00:11:22:33:44:55"
/// is b = {0x55, 0x44, 0x33, 0x22, 0x11, 0x00}. Same layout as bdaddr_t (6 bytes, packed).
struct BdAddr {
  std::array<std::uint8_t, 6> b{};
  friend bool operator==(const BdAddr&, const BdAddr&) = default;
};

/// Parses "XX:XX:XX:XX:XX:XX" (hex, either case, ':' separators, nothing else); else an
/// Error (kind invalid, no pointer: the caller knows where the text came from) naming the
/// problem: "bad Bluetooth address \"00:11\": length 5, not 17 (expected six hex pairs …)".
Expected<BdAddr> parse_bdaddr(std::string_view text);

/// "00:11:22:33:44:55" (upper-case hex, most significant byte first).
std::string to_string(const BdAddr& address);

/// The kernel's struct sockaddr_rc: { sa_family_t rc_family; bdaddr_t rc_bdaddr; uint8_t
/// rc_channel; } — 2 + 6 + 1 bytes, padded to 10 by the alignment of sa_family_t.
struct SockaddrRc {
  sa_family_t rc_family = af_bluetooth;
  BdAddr rc_bdaddr{};
  std::uint8_t rc_channel = 0;
};
static_assert(sizeof(BdAddr) == 6, "bdaddr_t is 6 bytes");
static_assert(offsetof(SockaddrRc, rc_bdaddr) == 2, "rc_bdaddr follows the 2-byte family");
static_assert(offsetof(SockaddrRc, rc_channel) == 8, "rc_channel follows the address");
static_assert(sizeof(SockaddrRc) == 10, "sockaddr_rc is 10 bytes with padding");

/// The socket address of an RFCOMM server channel (1–30) on a device.
SockaddrRc make_sockaddr_rc(const BdAddr& address, std::uint8_t channel);

}  // namespace rimu::transport
