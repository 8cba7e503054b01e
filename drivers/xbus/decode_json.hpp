#pragma once
// JSON-lines rendering of decoded Xbus messages: the output of `rimuctl decode`.
#include <cstdint>
#include <string>

#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/frame_parser.hpp"

namespace rimu::xbus {

/**
 * @brief Appends one JSON line (ending in '\n') describing `frame` (INTERFACES.md,
 * `rimuctl decode`).
 *
 * `{"offset":…,"mid":54,"name":"MTData2","fields":{…}}`: MTData2 items under their vendor
 * names (reals as numbers or arrays, printed to round-trip; unknown items as
 * `"0xXXXX":"hex"`), bridge frames as `"name":"ReedEdge"` with seq, level and elapsed_us,
 * other messages with their decoded fields (or `"payload":"hex"`). A payload that fails to
 * decode gets `"error":"reason"` and `"payload":"hex"` instead of fields. A BID other than
 * 0xFF is shown as `"bid"`.
 */
void append_frame_json(std::string& out, const Frame& frame,
                       std::uint8_t bridge_mid = default_bridge_mid);

/// Appends the final line `{"summary":{"frames":…,"bad_checksum":…,…}}\n`.
void append_summary_json(std::string& out, const FrameParserCounters& counters);

}  // namespace rimu::xbus
