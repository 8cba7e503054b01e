// The metrics listener over real TCP sockets on loopback: the page for GET /metrics, 404,
// 405, 400, 431, the allow-list, the connection bound, slow clients, shared snapshots.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "daemon/message_format.hpp"
#include "daemon/metrics/metrics_server.hpp"

namespace rimu::metrics {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;

/// A server on 127.0.0.1:any with its io_context on a thread of its own.
class ServerFixture {
 public:
  explicit ServerFixture(MetricsServerOptions o = {}, std::vector<std::string> allow = {"127.0.0.0/8"}) {
    o.listen = asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    o.allow = *publish::AllowList::parse(allow);
    StatusFacts f;
    f.frames.frames = 1234;
    f.link.device_id = "037003F8";
    f.service.emplace();
    status_ = status_message(f).dump();
    server_ = std::make_unique<MetricsServer>(io_, o, [this](std::function<void(std::string)> done) {
      ++snapshots_;
      done(status_);
    });
    server_->start();
    port_ = server_->local_endpoint().port();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~ServerFixture() {
    guard_.reset();
    io_.stop();
    thread_.join();
    server_.reset();
  }
  std::uint16_t port() const { return port_; }
  int snapshots() const { return snapshots_.load(); }
  /// Runs `fn` on the server's thread and returns what it returns.
  template <class F>
  auto on_io(F fn) {
    std::promise<decltype(fn())> p;
    asio::post(io_, [&] { p.set_value(fn()); });
    return p.get_future().get();
  }
  HttpCounters counters() {
    return on_io([this] { return server_->counters(); });
  }
  MetricsServer& server() { return *server_; }

 private:
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> guard_ = asio::make_work_guard(io_);
  std::string status_;
  std::atomic<int> snapshots_{0};
  std::unique_ptr<MetricsServer> server_;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

/// A blocking TCP client with a 5 s bound on each receive.
class TcpClient {
 public:
  explicit TcpClient(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    timeval tv{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~TcpClient() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send(const std::string& s) const { (void)::send(fd_, s.data(), s.size(), MSG_NOSIGNAL); }
  /// Everything until the server closes; nullopt when it did not close within 5 s.
  std::optional<std::string> read_all() const {
    std::string out;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n == 0) return out;
      if (n < 0) return errno == ECONNRESET ? std::optional<std::string>(out) : std::nullopt;
      out.append(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

std::string ms_exchange(std::uint16_t port, const std::string& request) {
  TcpClient c(port);
  if (!c.connected()) return "<no connection>";
  c.send(request);
  return c.read_all().value_or("<not closed>");
}

std::string ms_body(const std::string& response) {
  const std::size_t p = response.find("\r\n\r\n");
  return p == std::string::npos ? std::string() : response.substr(p + 4);
}

TEST(MetricsServer, GetMetricsServesThePage) {
  ServerFixture s;
  const std::string r = ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\nHost: localhost\r\n\r\n");
  ASSERT_EQ(r.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << r;
  EXPECT_NE(r.find("Content-Type: text/plain; version=0.0.4"), std::string::npos) << r;
  const std::string body = ms_body(r);
  EXPECT_NE(r.find("Content-Length: " + std::to_string(body.size()) + "\r\n"), std::string::npos) << r;
  EXPECT_NE(body.find("\nrimu_frames_total 1234\n"), std::string::npos) << body;
  EXPECT_NE(body.find("rimu_device_info{device_id=\"037003F8\""), std::string::npos) << body;
  EXPECT_NE(body.find("\nrimu_uptime_seconds "), std::string::npos) << body;
  EXPECT_EQ(s.counters().ok, 1u);
}

TEST(MetricsServer, HeadGetsTheHeaderOnly) {
  ServerFixture s;
  const std::string r = ms_exchange(s.port(), "HEAD /metrics HTTP/1.1\r\n\r\n");
  ASSERT_EQ(r.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << r;
  EXPECT_EQ(ms_body(r), "");
  EXPECT_EQ(r.find("Content-Length: 0\r\n"), std::string::npos) << r;
}

TEST(MetricsServer, UnknownPathMethodAndGarbageAreRefused) {
  ServerFixture s;
  EXPECT_EQ(ms_exchange(s.port(), "GET / HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 404 ", 0), 0u);
  EXPECT_EQ(ms_exchange(s.port(), "GET /api/v1/query HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 404 ", 0), 0u);
  const std::string r405 = ms_exchange(s.port(), "POST /metrics HTTP/1.1\r\nContent-Length: 3\r\n\r\nabc");
  EXPECT_EQ(r405.rfind("HTTP/1.1 405 ", 0), 0u) << r405;
  EXPECT_NE(r405.find("Allow: GET, HEAD\r\n"), std::string::npos) << r405;
  EXPECT_EQ(ms_exchange(s.port(), "hello there\r\n\r\n").rfind("HTTP/1.1 400 ", 0), 0u);
  const HttpCounters c = s.counters();
  EXPECT_EQ(c.not_found, 2u);
  EXPECT_EQ(c.bad_method, 1u);
  EXPECT_EQ(c.bad_request, 1u);
  EXPECT_EQ(c.ok, 0u);
  EXPECT_EQ(s.snapshots(), 0);  // refusals cost the I/O thread nothing
}

TEST(MetricsServer, ARequestHeadOverTheBoundIs431) {
  ServerFixture s;
  const std::string r = ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\nX-Long: " + std::string(10000, 'a'));
  EXPECT_EQ(r.rfind("HTTP/1.1 431 ", 0), 0u) << r.substr(0, 200);
  EXPECT_EQ(s.counters().too_large, 1u);
}

TEST(MetricsServer, SourcesOutsideTheAllowListGetNothing) {
  ServerFixture s({}, {"10.0.0.0/8", "::1/128"});
  TcpClient c(s.port());
  ASSERT_TRUE(c.connected());  // the kernel accepts; rimud closes without a byte
  EXPECT_EQ(c.read_all(), std::optional<std::string>(""));
  EXPECT_EQ(s.counters().refused_sources, 1u);
  // A reload that allows loopback lets the next connection in.
  s.on_io([&] {
    s.server().set_allow(*publish::AllowList::parse({"127.0.0.1"}));
    return 0;
  });
  EXPECT_EQ(ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 200 ", 0), 0u);
  EXPECT_EQ(s.snapshots(), 1);
}

TEST(MetricsServer, ASlowClientIsClosed) {
  MetricsServerOptions o;
  o.timeout = 200ms;
  ServerFixture s(o);
  TcpClient c(s.port());
  ASSERT_TRUE(c.connected());
  c.send("GET /metr");  // and nothing more
  EXPECT_EQ(c.read_all(), std::optional<std::string>(""));  // closed by the server (read bounded at 5 s)
  EXPECT_EQ(s.counters().timeouts, 1u);
}

TEST(MetricsServer, ConnectionsOverTheBoundGet503) {
  MetricsServerOptions o;
  o.max_connections = 2;
  ServerFixture s(o);
  TcpClient a(s.port()), b(s.port());
  ASSERT_TRUE(a.connected() && b.connected());
  a.send("GET /met");
  b.send("GET /met");
  // Accepted in order: a and b hold both places when the third comes.
  const std::string r = ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 503 ", 0), 0u) << r;
  EXPECT_EQ(s.counters().busy, 1u);
  // The two finish their requests and are served.
  a.send("rics HTTP/1.1\r\n\r\n");
  b.send("rics HTTP/1.1\r\n\r\n");
  EXPECT_EQ(a.read_all().value_or("").rfind("HTTP/1.1 200 ", 0), 0u);
  EXPECT_EQ(b.read_all().value_or("").rfind("HTTP/1.1 200 ", 0), 0u);
}

TEST(MetricsServer, ScrapesShareASnapshotWhileItIsFresh) {
  MetricsServerOptions fresh;
  fresh.snapshot_reuse = std::chrono::hours(1);
  ServerFixture s(fresh);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 200 ", 0), 0u);
  EXPECT_EQ(s.snapshots(), 1);
  MetricsServerOptions never;
  never.snapshot_reuse = 0ms;
  ServerFixture t(never);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ms_exchange(t.port(), "GET /metrics HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 200 ", 0), 0u);
  EXPECT_EQ(t.snapshots(), 3);
}

TEST(MetricsServer, TheResponderCountsItself) {
  ServerFixture s;
  (void)ms_exchange(s.port(), "GET /nope HTTP/1.1\r\n\r\n");
  const std::string body = ms_body(ms_exchange(s.port(), "GET /metrics HTTP/1.1\r\n\r\n"));
  EXPECT_NE(body.find("rimu_metrics_responses_total{code=\"404\"} 1\n"), std::string::npos) << body;
}

TEST(MetricsServer, BindFailureNamesTheAddress) {
  ServerFixture s;
  asio::io_context io;
  MetricsServerOptions o;
  o.listen = asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), s.port());
  try {
    MetricsServer second(io, o, [](std::function<void(std::string)>) {});
    FAIL() << "bound a port in use";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen for metrics on 127.0.0.1:" + std::to_string(s.port())),
              std::string::npos)
        << e.what();
  }
}

TEST(MetricsEndpoint, ParsesTheConfigsSyntax) {
  EXPECT_EQ(*metrics_endpoint("127.0.0.1:9464"), asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 9464));
  EXPECT_EQ(*metrics_endpoint("[::1]:9464"), asio::ip::tcp::endpoint(asio::ip::make_address("::1"), 9464));
  for (const char* bad : {"nowhere", "127.0.0.1:0", "300.1.1.1:9464", "[x]:1"}) {
    const auto r = metrics_endpoint(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().kind, ErrorKind::invalid) << bad;
    EXPECT_EQ(r.error().pointer, "/publish/metrics");
    EXPECT_EQ(r.error().text().rfind("/publish/metrics: \"" + std::string(bad) + "\": ", 0), 0u) << r.error().text();
  }
}

}  // namespace
}  // namespace rimu::metrics
