#pragma once
// rimu-sim --tcp HOST:PORT: a listening socket serving one client at a time.
#include <cstdint>
#include <memory>
#include <string>

#include "tools/rimu-sim/endpoint.hpp"

namespace rimu::sim {

/**
 * @brief A TCP server with one client at a time (a bridge on Wi-Fi, as rimud sees it).
 *
 * While a client is connected, further connections wait in the listen backlog; when it
 * disconnects, the next one is accepted. Port 0 binds an ephemeral port (see port()).
 */
class TcpEndpoint : public Endpoint {
 public:
  /// Binds and listens on `host_port` ("127.0.0.1:4001", "[::1]:0", "0.0.0.0:4001");
  /// nullptr with `error` set on failure.
  static std::unique_ptr<TcpEndpoint> create(const std::string& host_port, std::string& error);
  ~TcpEndpoint() override;

  void add_waits(std::vector<pollfd>& fds, bool want_write) const override;
  LinkEvent service(std::span<const pollfd> fds, std::vector<std::uint8_t>& in) override;
  std::ptrdiff_t write_some(std::span<const std::uint8_t> bytes) override;
  void disconnect() override;
  bool connected() const override { return client_ >= 0; }
  std::string describe() const override;

  /// The bound port (the real one when 0 was asked for).
  std::uint16_t port() const { return port_; }
  const std::string& host() const { return host_; }

 private:
  TcpEndpoint() = default;

  int listener_ = -1;
  int client_ = -1;
  std::string host_;
  std::uint16_t port_ = 0;
  std::string peer_;
};

/// Splits "host:port" / "[v6]:port"; false when malformed.
bool split_host_port(const std::string& text, std::string& host, std::string& port);

}  // namespace rimu::sim
