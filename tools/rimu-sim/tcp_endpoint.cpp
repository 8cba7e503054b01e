#include "tools/rimu-sim/tcp_endpoint.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace rimu::sim {
namespace {

std::string address_text(const sockaddr* sa) {
  std::array<char, INET6_ADDRSTRLEN> host{};
  std::uint16_t port = 0;
  if (sa->sa_family == AF_INET6) {
    sockaddr_in6 a{};
    std::memcpy(&a, sa, sizeof a);
    ::inet_ntop(AF_INET6, &a.sin6_addr, host.data(), host.size());
    port = ntohs(a.sin6_port);
    std::string text = "[";  // piece by piece: g++ 12 -O3 warns falsely (-Wrestrict) on "[" + string
    text += host.data();
    text += "]:";
    text += std::to_string(port);
    return text;
  }
  sockaddr_in a{};
  std::memcpy(&a, sa, sizeof a);
  ::inet_ntop(AF_INET, &a.sin_addr, host.data(), host.size());
  port = ntohs(a.sin_port);
  return std::string(host.data()) + ":" + std::to_string(port);
}

}  // namespace

bool split_host_port(const std::string& text, std::string& host, std::string& port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon + 1 >= text.size()) return false;
  host = text.substr(0, colon);
  port = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.empty()) return false;
  for (char c : port) {
    if (c < '0' || c > '9') return false;
  }
  return port.size() <= 5 && std::stoul(port) <= 65535;
}

std::unique_ptr<TcpEndpoint> TcpEndpoint::create(const std::string& host_port, std::string& error) {
  std::string host, port;
  if (!split_host_port(host_port, host, port)) {
    error = "--tcp expects HOST:PORT, got \"" + host_port + "\"";
    return nullptr;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), port.c_str(), &hints, &found); rc != 0) {
    error = "cannot resolve " + host + ": " + ::gai_strerror(rc);
    return nullptr;
  }
  std::unique_ptr<TcpEndpoint> e(new TcpEndpoint());
  e->host_ = host;
  std::string last = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      last = std::strerror(errno);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 4) != 0) {
      last = std::strerror(errno);
      ::close(fd);
      continue;
    }
    e->listener_ = fd;
    break;
  }
  ::freeaddrinfo(found);
  if (e->listener_ < 0) {
    error = "cannot listen on " + host_port + ": " + last;
    return nullptr;
  }
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(e->listener_, reinterpret_cast<sockaddr*>(&bound), &len) == 0) {
    const std::string text = address_text(reinterpret_cast<const sockaddr*>(&bound));
    e->port_ = static_cast<std::uint16_t>(std::stoul(text.substr(text.rfind(':') + 1)));
  }
  return e;
}

TcpEndpoint::~TcpEndpoint() {
  for (int fd : {client_, listener_}) {
    if (fd >= 0) ::close(fd);
  }
}

void TcpEndpoint::add_waits(std::vector<pollfd>& fds, bool want_write) const {
  if (client_ >= 0) {
    fds.push_back({client_, static_cast<short>(POLLIN | (want_write ? POLLOUT : 0)), 0});
  } else {
    fds.push_back({listener_, POLLIN, 0});
  }
}

LinkEvent TcpEndpoint::service(std::span<const pollfd> fds, std::vector<std::uint8_t>& in) {
  if (fds.empty() || fds[0].revents == 0) return LinkEvent::none;
  if (client_ < 0) {
    sockaddr_storage peer{};
    socklen_t len = sizeof peer;
    const int fd = ::accept4(listener_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return LinkEvent::none;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    client_ = fd;
    peer_ = address_text(reinterpret_cast<const sockaddr*>(&peer));
    return LinkEvent::connected;
  }
  if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
    std::array<std::uint8_t, 4096> buf{};
    for (;;) {
      const ssize_t n = ::recv(client_, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n > 0) {
        in.insert(in.end(), buf.begin(), buf.begin() + n);
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) break;
      disconnect();  // 0: orderly close; else reset
      return LinkEvent::disconnected;
    }
  }
  return LinkEvent::none;
}

std::ptrdiff_t TcpEndpoint::write_some(std::span<const std::uint8_t> bytes) {
  if (client_ < 0) return -1;
  const ssize_t n = ::send(client_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n >= 0) return n;
  return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? 0 : -1;
}

void TcpEndpoint::disconnect() {
  if (client_ >= 0) ::close(client_);
  client_ = -1;
  peer_.clear();
}

std::string TcpEndpoint::describe() const {
  std::string s = "tcp " + (host_.find(':') != std::string::npos ? "[" + host_ + "]" : host_) + ":" +
                  std::to_string(port_);
  if (!peer_.empty()) s += " (client " + peer_ + ")";
  return s;
}

}  // namespace rimu::sim
