#pragma once
// The simulator's config file (rimu-sim --config): schema, defaults, validation, and the
// effective config written back as JSON (the truth header, docs/simulator.md).
#include <nlohmann/json.hpp>

#include "core/sim/sim_options.hpp"

namespace rimu::config {

/// Reads a rimu-sim config document over the defaults (`base`): unknown keys, wrong types and
/// out-of-range or inconsistent values throw ConfigError naming the key's JSON pointer.
sim::SimOptions load_sim_options(const nlohmann::json& doc, const sim::SimOptions& base = {});

/// Every key with its value, in the file's units: load_sim_options(to_json(o)) == o.
nlohmann::json sim_options_to_json(const sim::SimOptions& options);

}  // namespace rimu::config
