#pragma once
// rimu-sim --pty / --tcp: sets up the endpoint and the signals, plays, reports.
#include <nlohmann/json.hpp>

#include "core/sim/sim_options.hpp"
#include "tools/rimu-sim/cli.hpp"

namespace rimu::sim {

/// Exit status of rimu-sim when the pseudo-terminal or the socket cannot be set up.
inline constexpr int exit_os_error = 71;

/// Runs the real-time device until the stream ends or SIGTERM/SIGINT; returns the exit code
/// (0, 71 endpoint setup failed, 73 truth file not writable, 74 truth write error).
int run_live(const CommandLine& cl, const SimOptions& options, const nlohmann::json& effective_config);

}  // namespace rimu::sim
