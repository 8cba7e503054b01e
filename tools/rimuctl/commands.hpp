#pragma once
// rimuctl subcommands: each `int run_X(args)` gets the words after the subcommand name
// and returns the process exit code (0 ok, 1 failure, 64 bad command line, 66 no input).
#include <string>
#include <vector>

namespace rimu::ctl {

using Args = std::vector<std::string>;

int run_decode(const Args& args);  // rimuctl decode IN            (decode_cmd.cpp)
int run_eval(const Args& args);    // rimuctl eval --jsonl FILE …  (eval_cmd.cpp)
int run_watch(const Args& args);   // rimuctl watch [--daemon …]   (watch_cmd.cpp)
int run_status(const Args& args);  // rimuctl status [--daemon …]  (status_cmd.cpp)
int run_calibration(const Args& args);  // rimuctl calibration show|reset [--state DIR] (calibration_cmd.cpp)

}  // namespace rimu::ctl
