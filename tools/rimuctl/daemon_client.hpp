#pragma once
// rimuctl's side of rimud's control socket (INTERFACES.md "Subscription protocol"): one UDP
// socket to the daemon's control address, requests out, datagrams in with a timeout.
// Protocol 2: subscribe, unsubscribe and status carry the cookie of rimud's last
// `challenge` ("" before the first); a challenge is answered by sending the request again
// with its cookie (docs/consumers.md "Subscribing").
#include <boost/asio/ip/udp.hpp>

#include <chrono>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace rimu::ctl {

inline constexpr const char* default_daemon = "127.0.0.1:47830";

class DaemonClient {
 public:
  /// `address` is HOST:PORT ("[::1]:47830" for IPv6), as given (for messages); `target` its
  /// endpoint (publish::resolve_udp_endpoint). Throws std::system_error when no socket can
  /// be opened.
  DaemonClient(const std::string& address, const boost::asio::ip::udp::endpoint& target);
  ~DaemonClient();
  DaemonClient(const DaemonClient&) = delete;
  DaemonClient& operator=(const DaemonClient&) = delete;

  /// Sends one request datagram (with the current cookie when it is a subscribe,
  /// unsubscribe or status).
  bool send(const std::string& request);
  /// The next datagram within `timeout`; nullopt on timeout or when interrupted (EINTR).
  std::optional<std::string> receive(std::chrono::milliseconds timeout);
  /// Sends `request` and waits for a reply (ack, error, status or version) for up to
  /// `timeout`, sending it once more half way (UDP may lose it). Other datagrams (stream
  /// messages of an earlier subscription) are skipped; a challenge is taken (take_challenge)
  /// and the request sent again with its cookie.
  std::optional<nlohmann::json> request(const std::string& request, std::chrono::milliseconds timeout);
  /// When `message` is a challenge: keeps its cookie for the next requests and returns
  /// true (the caller sends its request again).
  bool take_challenge(const nlohmann::json& message);
  const std::string& cookie() const { return cookie_; }

  const std::string& address() const { return address_; }
  /// The host answered "port unreachable": nothing listens at the address.
  bool refused() const { return refused_; }

 private:
  std::string address_;
  std::string with_cookie(const std::string& request) const;

  int fd_ = -1;
  bool refused_ = false;
  std::string cookie_;
};

/// An `error` reply as "CODE MSG", with a hint when the daemon seems older than protocol 2
/// (it refuses the "cookie" key as bad_request).
std::string refusal_text(const nlohmann::json& error);

/// "no reply from ADDR within 2 s — is rimud running there, and is this host in publish.allow?"
/// (or, when the port was refused, that nothing listens there).
std::string no_reply_message(const DaemonClient& client, std::chrono::milliseconds timeout);

}  // namespace rimu::ctl
