// rimuctl — the rimu client: watch, status, decode, eval, calibration, export (INTERFACES.md).
#include <string>
#include <vector>

#include "daemon/exit_status.hpp"
#include "config/cli_app.hpp"
#include "tools/rimuctl/commands.hpp"

int main(int argc, char** argv) {
  using namespace rimu::ctl;
  CLI::App app("rimuctl: the client of the rimu daemon, and the tools for the files rimu programs write.",
               "rimuctl");
  rimu::cli::configure(app);
  app.set_version_flag("--version", std::string("rimuctl ") + RIMU_VERSION, "print the version");
  app.require_subcommand(1);
  app.footer("'rimuctl COMMAND --help' shows a command's options.\n"
             "Exit: 0 ok, 1 rimud did not answer or refused, or the work failed; 64 bad command line;\n"
             "66 input not found; 74 the output could not be written (export).");
  const std::vector<Command> commands = {add_watch(app), add_status(app), add_decode(app), add_eval(app),
                                         add_calibration(app), add_export(app)};
  if (const auto status = rimu::cli::parse(app, argc, argv)) return *status;
  for (const Command& c : commands)
    if (c.app->parsed()) return c.run();
  return EX_SOFTWARE;  // require_subcommand(1) lets no parse end here
}
