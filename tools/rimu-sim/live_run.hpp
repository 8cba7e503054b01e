#pragma once
// rimu-sim --pty / --tcp: sets up the endpoint and the signals, plays, reports.
#include <nlohmann/json.hpp>

#include "core/sim/sim_options.hpp"
#include "tools/rimu-sim/cli.hpp"

namespace rimu::sim {

/// Runs the real-time device until the stream ends or SIGTERM/SIGINT; returns the exit status
/// (EX_OK; EX_OSERR endpoint setup failed, EX_CANTCREAT truth file not writable, EX_IOERR
/// truth write error).
int run_live(const CommandLine& cl, const SimOptions& options, const nlohmann::json& effective_config);

}  // namespace rimu::sim
