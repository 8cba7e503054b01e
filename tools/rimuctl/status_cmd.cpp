// rimuctl status [--daemon HOST:PORT]: one `status` reply, pretty-printed (INTERFACES.md).
#include <cstdio>
#include <exception>
#include <string>

#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/daemon_client.hpp"

namespace rimu::ctl {
namespace {

constexpr auto status_timeout = std::chrono::milliseconds(2000);

void status_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rimuctl status [--daemon HOST:PORT]\n"
               "  asks rimud (default %s) for one status message and prints it as indented JSON;\n"
               "  exit 1 when no reply comes within %g s\n",
               default_daemon, static_cast<double>(status_timeout.count()) / 1000.0);
}

}  // namespace

int run_status(const Args& args) {
  std::string daemon = default_daemon;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      status_usage(stdout);
      return 0;
    }
    if (args[i] == "--daemon" && i + 1 < args.size()) {
      daemon = args[++i];
    } else {
      std::fprintf(stderr, "rimuctl status: unexpected argument '%s'\n", args[i].c_str());
      status_usage(stderr);
      return 64;
    }
  }
  try {
    DaemonClient client(daemon);
    const auto reply = client.request(R"({"cmd":"status"})", status_timeout);
    if (!reply) {
      std::fprintf(stderr, "rimuctl status: %s\n", no_reply_message(client, status_timeout).c_str());
      return 1;
    }
    if (reply->value("type", "") == "error") {
      std::fprintf(stderr, "rimuctl status: rimud refused: %s %s\n", reply->value("code", "?").c_str(),
                   reply->value("msg", "").c_str());
      return 1;
    }
    std::printf("%s\n", reply->dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return std::fflush(stdout) == 0 ? 0 : 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rimuctl status: --daemon %s\n", e.what());
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rimuctl status: %s\n", e.what());
    return 1;
  }
}

}  // namespace rimu::ctl
