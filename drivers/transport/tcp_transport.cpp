#include "drivers/transport/tcp_transport.hpp"

#include "drivers/transport/link_reason.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/error.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <utility>

namespace rimu::transport {

namespace asio = boost::asio;
using asio::ip::tcp;

std::string describe(const TcpOptions& o) {
  const bool v6 = o.host.find(':') != std::string::npos;
  return "tcp:" + (v6 ? "[" + o.host + "]" : o.host) + ":" + std::to_string(o.port);
}

/// One connection attempt; kept alive by its own pending handlers.
struct TcpOpener::Attempt : std::enable_shared_from_this<TcpOpener::Attempt> {
  Attempt(asio::io_context& io, OpenHandler h) : resolver(io), socket(io), timer(io), handler(std::move(h)) {}
  tcp::resolver resolver;
  tcp::socket socket;
  asio::steady_timer timer;
  OpenHandler handler;
  bool timed_out = false;
  bool done = false;

  void finish(OpenResult result) {
    if (done) return;
    done = true;
    timer.cancel();
    OpenHandler h = std::move(handler);
    h(std::move(result));
  }
  void abort() {
    boost::system::error_code ignored;
    resolver.cancel();
    socket.close(ignored);
  }
};

TcpOpener::TcpOpener(asio::io_context& io, TcpOptions options) : io_(io), options_(std::move(options)) {}

TcpOpener::~TcpOpener() {
  if (attempt_) {
    attempt_->done = true;  // no handler after destruction
    attempt_->abort();
  }
}

void TcpOpener::cancel() {
  if (attempt_) attempt_->abort();
}

void TcpOpener::async_open(OpenHandler handler) {
  auto attempt = std::make_shared<Attempt>(io_, std::move(handler));
  attempt_ = attempt;
  const std::string what = "cannot connect to " + describe(options_).substr(4);
  const TcpOptions o = options_;
  auto fail = [what](const std::shared_ptr<Attempt>& a, boost::system::error_code ec) {
    if (a->timed_out) ec = asio::error::timed_out;
    a->finish(open_error(what, ec, TransportKind::tcp));
  };
  attempt->timer.expires_after(o.connect_timeout);
  attempt->timer.async_wait([weak = std::weak_ptr<Attempt>(attempt)](const boost::system::error_code& ec) {
    if (ec) return;
    if (auto a = weak.lock(); a && !a->done) {
      a->timed_out = true;
      a->abort();
    }
  });
  attempt->resolver.async_resolve(
      o.host, std::to_string(o.port),
      [attempt, o, fail](const boost::system::error_code& ec, const tcp::resolver::results_type& results) {
        if (attempt->done) return;
        if (ec) {
          fail(attempt, ec);
          return;
        }
        asio::async_connect(attempt->socket, results,
                            [attempt, o, fail](const boost::system::error_code& cec, const tcp::endpoint& peer) {
                              if (attempt->done) return;
                              if (cec) {
                                fail(attempt, cec);
                                return;
                              }
                              boost::system::error_code ignored;
                              attempt->socket.set_option(tcp::no_delay(o.no_delay), ignored);
                              attempt->socket.set_option(asio::socket_base::keep_alive(o.keepalive), ignored);
                              (void)peer;
                              std::unique_ptr<Transport> transport =
                                  std::make_unique<TcpTransport>(std::move(attempt->socket), describe(o));
                              attempt->finish(std::move(transport));
                            });
      });
}

}  // namespace rimu::transport
