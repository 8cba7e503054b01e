#include "daemon/metrics/metrics_server.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/v6_only.hpp>
#include <boost/asio/socket_base.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <time.h>

#include <array>
#include <system_error>
#include <utility>
#include <vector>

#include "daemon/metrics/http_request.hpp"
#include "daemon/metrics/rate_meter.hpp"
#include "daemon/publish/host_port.hpp"

namespace rimu::metrics {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

double unix_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

/// The end of a request head: the blank line (CRLF CRLF, or LF LF from a sloppy client).
bool head_complete(std::string_view s) {
  return s.find("\r\n\r\n") != std::string_view::npos || s.find("\n\n") != std::string_view::npos;
}

}  // namespace

Expected<tcp::endpoint> metrics_endpoint(std::string_view text) {
  const Expected<asio::ip::udp::endpoint> ep = publish::resolve_udp_endpoint(text);  // same syntax and resolution
  if (!ep) return Error{ep.error().kind, "/publish/metrics", ep.error().text()};
  return tcp::endpoint{ep->address(), ep->port()};
}

struct MetricsServer::State : std::enable_shared_from_this<State> {
  State(asio::io_context& i, MetricsServerOptions opts, StatusSource src)
      : io(i), acceptor(i), retry(i), o(std::move(opts)), source(std::move(src)) {}

  void accept();
  void on_accepted(tcp::socket socket);
  /// Calls `done` with the page, now or when the next snapshot is in.
  void with_page(std::function<void(const std::string&)> done);
  void on_status(std::string text);
  std::string page() const;

  asio::io_context& io;
  tcp::acceptor acceptor;
  asio::steady_timer retry;  ///< after an accept error (EMFILE…): try again shortly
  MetricsServerOptions o;
  StatusSource source;
  HttpCounters counters;
  std::size_t active = 0;
  bool stopped = false;
  const double start_unix = unix_now();
  const Clock::time_point start = Clock::now();

  nlohmann::json status = nlohmann::json::object();
  std::optional<Clock::time_point> status_at;
  std::optional<Clock::time_point> fetching_since;
  std::vector<std::function<void(const std::string&)>> waiting;
  RateMeter published_rate;
};

/// One accepted connection: read the head, answer, close. Lives in its handlers.
struct MetricsServer::Connection : std::enable_shared_from_this<Connection> {
  Connection(std::shared_ptr<State> s, tcp::socket sock)
      : state(std::move(s)), socket(std::move(sock)), timer(state->io) {
    ++state->active;
  }
  ~Connection() { --state->active; }

  void start() {
    timer.expires_after(state->o.timeout);
    timer.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      if (ec) return;
      if (!self->answered) ++self->state->counters.timeouts;
      self->close();
    });
    read();
  }

  void read() {
    socket.async_read_some(asio::buffer(buf), [self = shared_from_this()](const boost::system::error_code& ec,
                                                                            std::size_t n) {
      if (ec) {  // gone before the head was complete (or closed by the timer)
        self->close();
        return;
      }
      self->in.append(self->buf.data(), n);
      if (head_complete(self->in)) {
        self->answer();
      } else if (self->in.size() >= max_request_head_bytes) {
        ++self->state->counters.too_large;
        self->respond(too_large_response());
      } else {
        self->read();
      }
    });
  }

  void answer() {
    const Route r = route(in);
    switch (r) {
      case Route::metrics:
      case Route::head: {
        answered = true;  // waiting for the snapshot is the server's time, not the client's
        std::weak_ptr<Connection> weak = shared_from_this();
        state->with_page([weak, r](const std::string& page) {
          const auto self = weak.lock();
          if (!self || !self->socket.is_open()) return;
          ++self->state->counters.ok;
          self->respond(http_response(200, metrics_content_type, page, r == Route::metrics));
        });
        return;
      }
      case Route::not_found: ++state->counters.not_found; break;
      case Route::bad_method: ++state->counters.bad_method; break;
      case Route::bad_request: ++state->counters.bad_request; break;
    }
    respond(error_response(r));
  }

  void respond(std::string response) {
    answered = true;
    out = std::move(response);
    asio::async_write(socket, asio::buffer(out), [self = shared_from_this()](const boost::system::error_code& ec,
                                                                           std::size_t) {
      if (ec) {
        self->close();
        return;
      }
      // Closed for sending; whatever the client still sends is read and dropped until it
      // closes too (closing with unread bytes would reset the connection, and the client
      // could lose the response). The timer bounds it.
      boost::system::error_code e;
      self->socket.shutdown(tcp::socket::shutdown_send, e);
      self->drain();
    });
  }

  void drain() {
    socket.async_read_some(asio::buffer(buf), [self = shared_from_this()](const boost::system::error_code& ec,
                                                                            std::size_t) {
      if (ec) {
        self->close();
        return;
      }
      self->drain();
    });
  }

  void close() {
    boost::system::error_code ec;
    timer.cancel();
    socket.close(ec);
  }

  std::shared_ptr<State> state;
  tcp::socket socket;
  asio::steady_timer timer;
  std::array<char, 2048> buf{};
  std::string in;
  std::string out;
  bool answered = false;
};

void MetricsServer::State::accept() {
  if (stopped) return;
  acceptor.async_accept([self = shared_from_this()](const boost::system::error_code& ec, tcp::socket socket) {
    if (self->stopped || ec == asio::error::operation_aborted) return;
    if (ec) {
      spdlog::debug("metrics: accept: {}", ec.message());
      self->retry.expires_after(std::chrono::milliseconds(100));
      self->retry.async_wait([self](const boost::system::error_code& e) {
        if (!e) self->accept();
      });
      return;
    }
    self->on_accepted(std::move(socket));
    self->accept();
  });
}

void MetricsServer::State::on_accepted(tcp::socket socket) {
  boost::system::error_code ec;
  const tcp::endpoint from = socket.remote_endpoint(ec);
  if (ec) return;  // gone already
  if (!o.allow.allows(from.address())) {
    ++counters.refused_sources;
    socket.close(ec);  // not a byte to a source outside publish.allow
    return;
  }
  if (active >= o.max_connections) {
    ++counters.busy;
    const std::string r = busy_response();
    (void)::send(socket.native_handle(), r.data(), r.size(), MSG_DONTWAIT | MSG_NOSIGNAL);  // best effort
    socket.close(ec);
    return;
  }
  std::make_shared<Connection>(shared_from_this(), std::move(socket))->start();
}

void MetricsServer::State::with_page(std::function<void(const std::string&)> done) {
  const Clock::time_point now = Clock::now();
  if (status_at && now - *status_at < o.snapshot_reuse) {
    done(page());
    return;
  }
  waiting.push_back(std::move(done));
  // One snapshot on its way at a time (one that never came back is given up after timeout).
  if (fetching_since && now - *fetching_since < o.timeout) return;
  fetching_since = now;
  source([weak = weak_from_this()](std::string text) {
    if (const auto self = weak.lock()) self->on_status(std::move(text));
  });
}

void MetricsServer::State::on_status(std::string text) {
  fetching_since.reset();
  const Clock::time_point now = Clock::now();
  status = nlohmann::json::parse(text, nullptr, false);
  if (!status.is_object()) status = nlohmann::json::object();  // no status yet: the page without it
  status_at = now;
  if (status.contains("counters") && status["counters"].is_object()) {
    const nlohmann::json& c = status["counters"];
    if (c.contains("published") && c["published"].is_number()) published_rate.add(seconds(now), c["published"].get<double>());
  }
  const std::string text_page = page();
  std::vector<std::function<void(const std::string&)>> ready;
  ready.swap(waiting);
  for (const auto& d : ready) d(text_page);
}

std::string MetricsServer::State::page() const {
  PageExtras x;
  x.start_time_s = start_unix;
  x.uptime_s = std::chrono::duration<double>(Clock::now() - start).count();
  x.published_rate = published_rate.rate();
  x.http = counters;
  return metrics_text(status, x);
}

MetricsServer::MetricsServer(asio::io_context& io, MetricsServerOptions options, StatusSource source)
    : state_(std::make_shared<State>(io, std::move(options), std::move(source))) {
  tcp::acceptor& a = state_->acceptor;
  const tcp::endpoint& ep = state_->o.listen;
  boost::system::error_code ec;
  a.open(ep.protocol(), ec);
  if (!ec) a.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec && ep.address().is_v6() && ep.address().is_unspecified())
    a.set_option(asio::ip::v6_only(false), ec);  // [::] serves IPv4 clients too
  if (!ec) a.bind(ep, ec);
  if (!ec) a.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    const std::string addr = (ep.address().is_v6() ? "[" + ep.address().to_string() + "]" : ep.address().to_string()) +
                             ":" + std::to_string(ep.port());
    throw std::system_error(ec.value(), std::generic_category(), "cannot listen for metrics on " + addr);
  }
}

MetricsServer::~MetricsServer() { stop(); }

void MetricsServer::start() {
  state_->stopped = false;
  state_->accept();
}

void MetricsServer::stop() {
  if (state_->stopped) return;
  state_->stopped = true;
  boost::system::error_code ec;
  state_->acceptor.close(ec);
  state_->retry.cancel();
}

void MetricsServer::set_allow(publish::AllowList allow) { state_->o.allow = std::move(allow); }

tcp::endpoint MetricsServer::local_endpoint() const {
  boost::system::error_code ec;
  return state_->acceptor.local_endpoint(ec);
}

const HttpCounters& MetricsServer::counters() const { return state_->counters; }

}  // namespace rimu::metrics
