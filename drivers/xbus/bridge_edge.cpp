#include "drivers/xbus/bridge_edge.hpp"

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/frame_writer.hpp"

namespace rimu::xbus {

std::array<std::uint8_t, bridge_edge_payload_size> encode_bridge_edge(const BridgeEdge& edge) {
  std::array<std::uint8_t, bridge_edge_payload_size> p{};
  store_be16(&p[0], edge.seq);
  p[2] = edge.level;
  store_be32(&p[3], edge.elapsed_us);
  return p;
}

void append_bridge_edge_frame(std::vector<std::uint8_t>& out, const BridgeEdge& edge,
                              std::uint8_t mid, std::uint8_t bid) {
  const auto payload = encode_bridge_edge(edge);
  append_frame(out, mid, payload, bid);
}

Expected<BridgeEdge> decode_bridge_edge(std::span<const std::uint8_t> payload) {
  if (payload.size() != bridge_edge_payload_size) {
    return DecodeError::format("bridge edge payload is %zu bytes, expected 7", payload.size());
  }
  BridgeEdge e;
  e.seq = load_be16(&payload[0]);
  e.level = payload[2];
  e.elapsed_us = load_be32(&payload[3]);
  return e;
}

}  // namespace rimu::xbus
