#pragma once
// The `event` message of an RmEvent: its structured fields and the sentence for a person.
#include <nlohmann/json.hpp>
#include <string>

#include "core/rm/rm_event.hpp"

namespace rimu {

/// The sentence for a person ("axial gyro bias +12.3 deg/h from 28.5 s locked").
std::string event_detail(const RmEvent& ev);
/// The kind's fields under their message names (rad/s, s), without type/v/t/event/detail.
nlohmann::json event_fields(const RmEvent& ev);

}  // namespace rimu
