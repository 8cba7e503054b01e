#include "config/cli_app.hpp"

#include <sysexits.h>  // the statuses daemon/exit_status.hpp lists (config/ is below it)

#include <iostream>
#include <vector>

namespace rimu::cli {
namespace {

/// "rimuctl eval": the program and the subcommands the parse had entered.
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* sub = &app; !sub->get_subcommands().empty();) {
    sub = sub->get_subcommands().front();
    path += " " + sub->get_name();
  }
  return path;
}

}  // namespace

void configure(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.get_formatter()->column_width(32);
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);  // the help of the (sub)command that was asked, on stdout
    return EX_OK;
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return EX_OK;
  } catch (const CLI::CallForVersion& e) {
    app.exit(e);
    return EX_OK;
  } catch (const CLI::ParseError& e) {
    // CLI11 checks what is required before it complains of words it did not know; an
    // unknown flag is the likelier mistake (a misspelt required one, say), so it is named.
    const std::vector<std::string> unknown = app.remaining(true);
    const std::string what = unknown.empty() ? e.what() : CLI::ExtrasError(unknown).what();
    const std::string path = command_path(app);
    std::cerr << path << ": " << what << "\n(see " << path << " --help)\n";
    return EX_USAGE;
  }
}

CLI::Validator non_empty() {
  return CLI::Validator([](std::string& text) { return text.empty() ? std::string("must not be empty") : ""; }, "");
}

}  // namespace rimu::cli
