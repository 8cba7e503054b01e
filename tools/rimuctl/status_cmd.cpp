// rimuctl status [--daemon HOST:PORT]: one `status` reply, pretty-printed (INTERFACES.md).
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "daemon/exit_status.hpp"
#include "daemon/publish/host_port.hpp"
#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/daemon_client.hpp"

namespace rimu::ctl {
namespace {

constexpr auto status_timeout = std::chrono::milliseconds(2000);

/// Asks `daemon` for one status and prints it.
int run_status(const std::string& daemon) {
  const Expected<boost::asio::ip::udp::endpoint> target = publish::resolve_udp_endpoint(daemon);
  if (!target) {
    std::fprintf(stderr, "rimuctl status: --daemon %s\n", target.error().text().c_str());
    return EX_USAGE;
  }
  try {
    DaemonClient client(daemon, *target);
    const auto reply = client.request(R"({"cmd":"status"})", status_timeout);
    if (!reply) {
      std::fprintf(stderr, "rimuctl status: %s\n", no_reply_message(client, status_timeout).c_str());
      return EXIT_FAILURE;
    }
    if (reply->value("type", "") == "error") {
      std::fprintf(stderr, "rimuctl status: rimud refused: %s\n", refusal_text(*reply).c_str());
      return EXIT_FAILURE;
    }
    std::printf("%s\n", reply->dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return std::fflush(stdout) == 0 ? EX_OK : EXIT_FAILURE;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rimuctl status: %s\n", e.what());
    return EXIT_FAILURE;
  }
}

}  // namespace

Command add_status(CLI::App& app) {
  auto* sub = app.add_subcommand("status", "one status of rimud, pretty-printed");
  sub->footer("Asks rimud for one status message and prints it as indented JSON; exit 1 when no reply\n"
              "comes within " + std::to_string(status_timeout.count() / 1000) + " s.");
  auto daemon = std::make_shared<std::string>(default_daemon);
  sub->add_option("--daemon", *daemon, std::string("rimud's control address (default ") + default_daemon + ")")
      ->type_name("HOST:PORT");
  return {sub, [daemon] { return run_status(*daemon); }};
}

}  // namespace rimu::ctl
