#pragma once
// publish.metrics: a small HTTP/1.x responder for Prometheus, on an io_context the caller
// runs (rimud: the main thread's, never the I/O thread's). Each connection is one request:
// GET /metrics gets the page (daemon/metrics/metrics_text.hpp) of a `status` snapshot,
// then the connection is closed.
//
// Off the sample path: the snapshot comes from a StatusSource (rimud: posted to the I/O
// thread, which builds the `status` text as for a `status` request, and posted back); all
// parsing, formatting and socket work is on this io_context. Scrapes that come while a
// snapshot is on its way wait for it, and a snapshot younger than snapshot_reuse serves the
// next scrapes too: the I/O thread builds at most one per snapshot_reuse however often
// it is scraped.
//
// Bounds: sources outside publish.allow are closed without a byte; at most
// max_connections at once (more: 503 and closed); a request head of at most
// max_request_head_bytes (431); a connection lives at most `timeout` (a slow client is
// closed); unknown path 404, other methods 405, a malformed request line 400.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "daemon/metrics/metrics_text.hpp"
#include "daemon/publish/allow_list.hpp"

namespace rimu::metrics {

struct MetricsServerOptions {
  boost::asio::ip::tcp::endpoint listen;
  publish::AllowList allow;
  std::size_t max_connections = 8;
  /// From accept to the last byte of the response (and the client's close).
  std::chrono::milliseconds timeout{5000};
  /// A status snapshot younger than this serves a scrape without asking for a new one.
  std::chrono::milliseconds snapshot_reuse{500};
};

/// The TCP endpoint of publish.metrics ("127.0.0.1:9464", "[::1]:9464", a host name: its
/// first address). Else the Error with pointer "/publish/metrics" (kind as
/// publish::resolve_udp_endpoint's).
Expected<boost::asio::ip::tcp::endpoint> metrics_endpoint(std::string_view text);

class MetricsServer {
 public:
  /// Asked for the current `status` message (JSON text); hands it to the callback later,
  /// on the server's io_context (or at once, from within the call).
  using StatusSource = std::function<void(std::function<void(std::string)>)>;

  /// Binds and listens (throws std::system_error naming the address). Call everything on
  /// the io_context's thread.
  MetricsServer(boost::asio::io_context& io, MetricsServerOptions options, StatusSource source);
  ~MetricsServer();
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  void start();
  /// Stops listening (connections already accepted finish or time out).
  void stop();
  /// SIGHUP: publish.allow again (connections already accepted are not affected).
  void set_allow(publish::AllowList allow);

  boost::asio::ip::tcp::endpoint local_endpoint() const;
  const HttpCounters& counters() const;

 private:
  struct State;
  struct Connection;
  std::shared_ptr<State> state_;
};

}  // namespace rimu::metrics
