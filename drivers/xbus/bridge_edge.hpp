#pragma once
// The bridge's reed-switch edge message inside the Xbus stream (INTERFACES.md "Bridge frame").
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/xbus/expected.hpp"
#include "drivers/xbus/frame.hpp"

namespace rimu::xbus {

inline constexpr std::uint8_t default_bridge_mid = 0xF1;  ///< `reed.bridge_mid` default
inline constexpr std::size_t bridge_edge_payload_size = 7;

/// One edge as the bridge reports it: payload `seq u16 | level u8 | elapsed_us u32` (BE).
struct BridgeEdge {
  std::uint16_t seq = 0;         ///< edge counter, wraps at 2^16 (loss detection)
  std::uint8_t level = 0;        ///< switch state after the edge: 1 closed, 0 open
  std::uint32_t elapsed_us = 0;  ///< µs from the end of the last forwarded MTData2 frame

  friend bool operator==(const BridgeEdge&, const BridgeEdge&) = default;
};

/// The 7-byte payload of an edge.
std::array<std::uint8_t, bridge_edge_payload_size> encode_bridge_edge(const BridgeEdge& edge);

/// Appends a complete bridge frame `FA FF <mid> 07 <payload> CS` to `out`.
void append_bridge_edge_frame(std::vector<std::uint8_t>& out, const BridgeEdge& edge,
                              std::uint8_t mid = default_bridge_mid, std::uint8_t bid = master_bid);

/// Decodes a bridge payload; an error unless it is exactly 7 bytes.
Expected<BridgeEdge> decode_bridge_edge(std::span<const std::uint8_t> payload);

}  // namespace rimu::xbus
