#include "drivers/transport/rfcomm_transport.hpp"

#include "drivers/transport/link_reason.hpp"

#include <boost/asio/error.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <utility>

namespace rimu::transport {

namespace asio = boost::asio;
using asio::generic::stream_protocol;

Expected<void> validate(const RfcommOptions& o) {
  if (const Expected<BdAddr> a = parse_bdaddr(o.address); !a)
    return Error::at(&o.address, "/address", a.error().message);
  return {};  // channel and connect_timeout: their ranges are the config schema's
}

std::string describe(const RfcommOptions& o) {
  return "rfcomm:" + o.address + "@" + std::to_string(o.channel);
}

stream_protocol::endpoint rfcomm_endpoint(const BdAddr& address, std::uint8_t channel) {
  const SockaddrRc sa = make_sockaddr_rc(address, channel);
  // The generic endpoint copies the bytes and takes the protocol from the caller.
  return stream_protocol::endpoint(&sa, sizeof sa, btproto_rfcomm);
}

struct RfcommOpener::Attempt {
  Attempt(asio::io_context& io, OpenHandler h) : socket(io), timer(io), handler(std::move(h)) {}
  stream_protocol::socket socket;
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
    socket.close(ignored);
  }
};

RfcommOpener::RfcommOpener(asio::io_context& io, RfcommOptions options)
    : io_(io), options_(std::move(options)), address_(parse_bdaddr(options_.address)) {}

RfcommOpener::~RfcommOpener() {
  if (attempt_) {
    attempt_->done = true;
    attempt_->abort();
  }
}

void RfcommOpener::cancel() {
  if (attempt_) attempt_->abort();
}

void RfcommOpener::async_open(OpenHandler handler) {
  auto attempt = std::make_shared<Attempt>(io_, std::move(handler));
  attempt_ = attempt;
  if (!address_) {  // options that did not pass validate(): every open fails, saying why
    const Error e{ErrorKind::invalid, "/address", address_.error().message};
    asio::post(io_, [attempt, e] { attempt->finish(e); });
    return;
  }
  const std::string target = describe(options_).substr(7);
  const std::string desc = describe(options_);
  boost::system::error_code ec;
  attempt->socket.open(stream_protocol(af_bluetooth, btproto_rfcomm), ec);
  if (ec) {
    Error e = open_error("cannot create a Bluetooth RFCOMM socket for " + target, ec, TransportKind::rfcomm);
    asio::post(io_, [attempt, e] { attempt->finish(e); });
    return;
  }
  attempt->timer.expires_after(options_.connect_timeout);
  attempt->timer.async_wait([weak = std::weak_ptr<Attempt>(attempt)](const boost::system::error_code& tec) {
    if (tec) return;
    if (auto a = weak.lock(); a && !a->done) {
      a->timed_out = true;
      a->abort();
    }
  });
  attempt->socket.async_connect(
      rfcomm_endpoint(*address_, options_.channel), [attempt, target, desc](boost::system::error_code cec) {
        if (attempt->done) return;
        if (cec) {
          if (attempt->timed_out) cec = asio::error::timed_out;
          attempt->finish(open_error("cannot connect to Bluetooth device " + target, cec, TransportKind::rfcomm));
          return;
        }
        std::unique_ptr<Transport> transport = std::make_unique<RfcommTransport>(std::move(attempt->socket), desc);
        attempt->finish(std::move(transport));
      });
}

}  // namespace rimu::transport
