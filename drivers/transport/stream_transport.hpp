#pragma once
// A Transport over any Asio stream (posix::stream_descriptor, ip::tcp::socket,
// generic::stream_protocol::socket).
#include "drivers/transport/transport.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/write.hpp>

#include <string>
#include <utility>

namespace rimu::transport {

/// Adapts an open Asio stream to the Transport interface; owns the stream.
template <typename Stream>
class StreamTransport : public Transport {
 public:
  StreamTransport(Stream stream, std::string description)
      : stream_(std::move(stream)), description_(std::move(description)) {}

  void async_read_some(std::span<std::byte> buffer, IoHandler handler) override {
    stream_.async_read_some(boost::asio::buffer(buffer.data(), buffer.size()), std::move(handler));
  }
  void async_write(std::span<const std::byte> data, IoHandler handler) override {
    boost::asio::async_write(stream_, boost::asio::buffer(data.data(), data.size()), std::move(handler));
  }
  void close() override {
    boost::system::error_code ignored;
    stream_.close(ignored);
  }
  bool is_open() const override { return stream_.is_open(); }
  const std::string& description() const override { return description_; }

  /// The underlying stream (e.g. for socket options or the native handle).
  Stream& stream() { return stream_; }

 private:
  Stream stream_;
  std::string description_;
};

}  // namespace rimu::transport
