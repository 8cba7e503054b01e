// The TCP client against a real loopback server.
#include "drivers/transport/reconnector.hpp"
#include "drivers/transport/tcp_transport.hpp"
#include "tests/drivers/transport/test_support.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include <memory>
#include <optional>
#include <string>

namespace rimu::transport {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;
using std::chrono::milliseconds;

/// A loopback server that accepts one connection, greets it with `greeting`, closes it
/// and stops listening (later connects are refused).
class GreetingServer {
 public:
  GreetingServer(asio::io_context& io, std::uint16_t port, std::string greeting)
      : acceptor_(io, tcp::endpoint(asio::ip::address_v4::loopback(), port)), greeting_(std::move(greeting)) {
    accept();
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  int accepted = 0;

 private:
  void accept() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
      if (ec) return;
      ++accepted;
      auto s = std::make_shared<tcp::socket>(std::move(socket));
      boost::system::error_code ignored;
      acceptor_.close(ignored);
      asio::async_write(*s, asio::buffer(greeting_), [s](const boost::system::error_code&, std::size_t) {
        boost::system::error_code ignored_too;
        s->shutdown(tcp::socket::shutdown_both, ignored_too);
        s->close(ignored_too);
      });
    });
  }
  tcp::acceptor acceptor_;
  std::string greeting_;
};

TEST(TcpTransport, ReceivesGoesDownWhenTheServerClosesAndReconnectsWhenItListensAgain) {
  asio::io_context io;
  auto server = std::make_unique<GreetingServer>(io, 0, "hello");
  const std::uint16_t port = server->port();

  TcpOptions to;
  to.port = port;
  ReconnectOptions ro;
  ro.backoff.initial = milliseconds(5);
  ro.backoff.max = milliseconds(20);
  int ups = 0;
  std::vector<std::string> downs;
  std::vector<std::string> retries;
  std::string data;
  LinkCallbacks cb;
  cb.on_up = [&](Transport& t) {
    ++ups;
    EXPECT_EQ(t.description(), "tcp:127.0.0.1:" + std::to_string(port));
  };
  cb.on_down = [&](const std::string& r) { downs.push_back(r); };
  cb.on_retry = [&](std::uint32_t, milliseconds, const std::string& r) { retries.push_back(r); };
  cb.on_data = [&](std::span<const std::byte> b) { data.append(reinterpret_cast<const char*>(b.data()), b.size()); };
  Reconnector reconnector(io, std::make_unique<TcpOpener>(io, to), ro, cb);
  reconnector.start();

  ASSERT_TRUE(test::run_until(io, [&] { return data == "hello" && downs.size() == 1; }));
  EXPECT_EQ(ups, 1);
  EXPECT_NE(downs[0].find("End of file \u2014 the bridge or server closed the connection"), std::string::npos)
      << downs[0];

  // The server no longer listens: connections are refused, with a hint.
  ASSERT_TRUE(test::run_until(io, [&] { return retries.size() >= 2; }));
  EXPECT_EQ(server->accepted, 1);
  server.reset();
  EXPECT_NE(retries.back().find("cannot connect to 127.0.0.1:" + std::to_string(port) + ": Connection refused"),
            std::string::npos)
      << retries.back();
  EXPECT_NE(retries.back().find("listening"), std::string::npos);

  // It listens again on the same port: the link comes back.
  server = std::make_unique<GreetingServer>(io, port, "again");
  ASSERT_TRUE(test::run_until(io, [&] { return data == "helloagain"; }));
  EXPECT_GE(ups, 2);
  reconnector.stop();
}

TEST(TcpTransport, WritesReachTheServer) {
  asio::io_context io;
  tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
  std::optional<tcp::socket> peer;
  acceptor.async_accept([&](const boost::system::error_code& ec, tcp::socket s) {
    ASSERT_FALSE(ec);
    peer.emplace(std::move(s));
  });
  TcpOptions to;
  to.port = acceptor.local_endpoint().port();
  TcpOpener opener(io, to);
  std::unique_ptr<Transport> link;
  opener.async_open([&](OpenResult r) {
    ASSERT_TRUE(r) << r.error().text();
    link = std::move(*r);
  });
  ASSERT_TRUE(test::run_until(io, [&] { return link && peer; }));
  const std::string request("\xFA\xFF\x00\x00\x01", 5);
  bool written = false;
  link->async_write(std::as_bytes(std::span(request)), [&](const boost::system::error_code& ec, std::size_t) {
    EXPECT_FALSE(ec);
    written = true;
  });
  ASSERT_TRUE(test::run_until(io, [&] { return written; }));
  std::string got(5, '\0');
  asio::read(*peer, asio::buffer(got));
  EXPECT_EQ(got, request);
}

TEST(TcpOptions, Describe) {
  TcpOptions o;
  EXPECT_EQ(describe(o), "tcp:127.0.0.1:4001");
  o.host = "::1";
  EXPECT_EQ(describe(o), "tcp:[::1]:4001");
}

}  // namespace
}  // namespace rimu::transport
