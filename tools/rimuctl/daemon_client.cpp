#include "tools/rimuctl/daemon_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>

#include <fmt/format.h>

namespace rimu::ctl {

DaemonClient::DaemonClient(const std::string& address, const boost::asio::ip::udp::endpoint& ep) : address_(address) {
  fd_ = ::socket(ep.address().is_v6() ? AF_INET6 : AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "socket");
  // A large receive buffer: a watch that falls behind for a moment (a busy machine, a slow
  // terminal) loses nothing of a 1 kHz stream until 4 MiB wait. The kernel caps SO_RCVBUF
  // at net.core.rmem_max; SO_RCVBUFFORCE (CAP_NET_ADMIN, e.g. root) goes beyond it.
  constexpr int receive_buffer = 4 << 20;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer, sizeof receive_buffer) != 0)
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
  // connect(): replies only from the daemon, and ICMP "port unreachable" becomes an error.
  if (::connect(fd_, ep.data(), static_cast<socklen_t>(ep.size())) != 0)
    throw std::system_error(errno, std::generic_category(), "connect to " + address);
}

DaemonClient::~DaemonClient() {
  if (fd_ >= 0) ::close(fd_);
}

std::string DaemonClient::with_cookie(const std::string& request) const {
  nlohmann::json j = nlohmann::json::parse(request, nullptr, false);
  if (!j.is_object() || !j.contains("cmd") || !j["cmd"].is_string()) return request;
  const std::string cmd = j["cmd"].get<std::string>();
  if (cmd != "subscribe" && cmd != "unsubscribe" && cmd != "status") return request;
  j["cookie"] = cookie_;
  return j.dump();
}

bool DaemonClient::take_challenge(const nlohmann::json& message) {
  if (!message.is_object() || message.value("type", "") != "challenge") return false;
  const auto c = message.find("cookie");
  if (c == message.end() || !c->is_string()) return false;
  cookie_ = c->get<std::string>();
  return true;
}

bool DaemonClient::send(const std::string& request) {
  const std::string r = with_cookie(request);
  return ::send(fd_, r.data(), r.size(), 0) >= 0;
}

std::optional<std::string> DaemonClient::receive(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
  std::string buf(65536, '\0');
  const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
  if (n < 0) {
    if (errno == ECONNREFUSED) refused_ = true;  // nobody listens there
    return std::nullopt;
  }
  buf.resize(static_cast<std::size_t>(n));
  return buf;
}

std::optional<nlohmann::json> DaemonClient::request(const std::string& request, std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  bool resent = false;
  send(request);
  for (;;) {
    const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
    if (elapsed >= timeout) return std::nullopt;
    if (!resent && elapsed >= timeout / 2) {
      send(request);
      resent = true;
    }
    const auto wait = (resent ? timeout : timeout / 2) - elapsed;
    const auto d = receive(std::max(std::chrono::milliseconds(1), wait));
    if (!d && refused_) return std::nullopt;  // "port unreachable": nobody will answer
    if (!d) continue;
    const nlohmann::json j = nlohmann::json::parse(*d, nullptr, false);
    if (j.is_discarded() || !j.is_object()) continue;
    if (take_challenge(j)) {  // prove we receive here: the same request with the cookie
      send(request);
      continue;
    }
    const std::string type = j.value("type", "");
    if (type == "ack" || type == "error" || type == "status" || type == "version") return j;
  }
}

std::string refusal_text(const nlohmann::json& error) {
  const std::string code = error.value("code", "?");
  std::string text = code;
  const std::string msg = error.value("msg", "");
  if (!msg.empty()) text += " " + msg;
  if (code == "bad_request") text += " (a rimud older than protocol 2 refuses the \"cookie\" this rimuctl sends)";
  return text;
}

std::string no_reply_message(const DaemonClient& client, std::chrono::milliseconds timeout) {
  if (client.refused())
    return fmt::format("nothing listens on {} (port unreachable) — is rimud running, and is that its publish.control?",
                       client.address());
  return fmt::format("no reply from {} within {:g} s — is rimud running there, and is this host in publish.allow?",
                     client.address(), static_cast<double>(timeout.count()) / 1000.0);
}

}  // namespace rimu::ctl
