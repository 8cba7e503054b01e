#include "drivers/transport/reconnector.hpp"

#include "drivers/transport/link_reason.hpp"

#include <boost/asio/error.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <spdlog/spdlog.h>

#include <utility>
#include <vector>

namespace rimu::transport {

namespace asio = boost::asio;

const char* to_string(LinkState state) {
  switch (state) {
    case LinkState::idle: return "idle";
    case LinkState::opening: return "opening";
    case LinkState::up: return "up";
    case LinkState::waiting: return "waiting";
    case LinkState::gave_up: return "gave_up";
    case LinkState::stopped: return "stopped";
  }
  return "?";
}

struct Reconnector::Impl : std::enable_shared_from_this<Reconnector::Impl> {
  /// The reads of one open transport. The read handler holds only this (16 bytes, so
  /// std::function stores it without allocating); `alive` goes false when the transport
  /// is dropped or the Reconnector is destroyed, and stale completions are ignored.
  struct ReadSession {
    Impl* impl = nullptr;
    bool alive = true;
  };

  Impl(asio::io_context& ctx, std::unique_ptr<Opener> op, ReconnectOptions o, LinkCallbacks cb)
      : io(ctx), opener(std::move(op)), options(std::move(o)), callbacks(std::move(cb)), timer(ctx) {
    if (callbacks.on_data) buffer.resize(options.read_buffer_bytes == 0 ? 4096 : options.read_buffer_bytes);
  }

  asio::io_context& io;
  std::unique_ptr<Opener> opener;
  ReconnectOptions options;
  LinkCallbacks callbacks;
  asio::steady_timer timer;
  std::unique_ptr<Transport> transport;
  std::vector<std::byte> buffer;
  LinkState state = LinkState::idle;
  std::uint32_t failures = 0;
  std::shared_ptr<ReadSession> read_session;  // the current transport's reads
  std::string last_reason;
  std::string last_logged;

  void open() {
    state = LinkState::opening;
    opener->async_open([weak = weak_from_this()](OpenResult result) {
      if (auto self = weak.lock()) self->opened(std::move(result));
    });
  }

  void opened(OpenResult result) {
    if (state != LinkState::opening) return;  // stopped meanwhile
    if (!result) {
      failed(result.error().message);
      return;
    }
    transport = std::move(*result);
    failures = 0;
    state = LinkState::up;
    last_logged.clear();
    spdlog::info("link up: {}", transport->description());
    if (callbacks.on_up) callbacks.on_up(*transport);
    if (callbacks.on_data && state == LinkState::up) {
      read_session = std::make_shared<ReadSession>(ReadSession{this, true});
      read();
    }
  }

  void read() {
    transport->async_read_some(buffer, [session = read_session](const boost::system::error_code& ec, std::size_t n) {
      if (!session->alive) return;
      session->impl->on_read(ec, n);
    });
  }

  void on_read(const boost::system::error_code& ec, std::size_t n) {
    if (ec) {
      lost(failure_reason(transport->description() + ": read failed", ec, opener->kind()));
      return;
    }
    const std::shared_ptr<ReadSession> session = read_session;
    callbacks.on_data(std::span<const std::byte>(buffer.data(), n));
    if (session->alive && state == LinkState::up) read();
  }

  void drop_transport() {
    if (read_session) {
      read_session->alive = false;
      read_session.reset();
    }
    if (!transport) return;
    transport->close();
    // Destroy it after the handlers that closing queued have run.
    asio::post(io, [t = std::shared_ptr<Transport>(std::move(transport))] {});
  }

  void lost(std::string reason) {
    if (state != LinkState::up) return;
    drop_transport();
    state = LinkState::waiting;
    last_reason = reason;
    spdlog::warn("link down: {}", reason);
    if (callbacks.on_down) callbacks.on_down(reason);
    if (state == LinkState::stopped) return;  // on_down called stop()
    schedule(reason);
  }

  void failed(const std::string& reason) {
    ++failures;
    last_reason = reason;
    const auto& limit = options.backoff.max_retries;
    if (limit && failures > *limit) {
      state = LinkState::gave_up;
      spdlog::error("giving up on {} after {} attempts: {}", opener->description(), failures, reason);
      if (callbacks.on_give_up) callbacks.on_give_up(reason);
      return;
    }
    schedule(reason);
  }

  void schedule(const std::string& reason) {
    const std::uint32_t attempt = failures;  // 0 right after a loss
    const auto delay = backoff_delay(options.backoff, attempt == 0 ? 0 : attempt - 1);
    state = LinkState::waiting;
    if (attempt > 0) {
      // Log a reason once; repeats of the same reason go to debug.
      if (reason != last_logged) {
        spdlog::warn("{} (retrying every {}\u2013{} ms)", reason, options.backoff.initial.count(),
                     options.backoff.max.count());
        last_logged = reason;
      } else {
        spdlog::debug("{} (attempt {}, next in {} ms)", reason, attempt, delay.count());
      }
      if (callbacks.on_retry) callbacks.on_retry(attempt, delay, reason);
      if (state != LinkState::waiting) return;  // stopped from the callback
    }
    timer.expires_after(delay);
    timer.async_wait([weak = weak_from_this()](const boost::system::error_code& ec) {
      auto self = weak.lock();
      if (!self || self->state != LinkState::waiting) return;
      if (ec == asio::error::operation_aborted) return;  // reconnect_now() or stop()
      self->open();
    });
  }

  void now() {
    if (state != LinkState::waiting) return;
    timer.cancel();
    open();
  }

  void halt() {
    state = LinkState::stopped;
    timer.cancel();
    opener->cancel();
    drop_transport();
  }
};

Reconnector::Reconnector(asio::io_context& io, std::unique_ptr<Opener> opener, ReconnectOptions options,
                         LinkCallbacks callbacks)
    : impl_(std::make_shared<Impl>(io, std::move(opener), std::move(options), std::move(callbacks))) {}

Reconnector::~Reconnector() { impl_->halt(); }

void Reconnector::start() {
  if (impl_->state == LinkState::idle) impl_->open();
}

void Reconnector::link_failed(std::string reason) {
  asio::post(impl_->io, [weak = std::weak_ptr<Impl>(impl_), reason = std::move(reason)]() mutable {
    if (auto self = weak.lock()) self->lost(std::move(reason));
  });
}

void Reconnector::reconnect_now() {
  asio::post(impl_->io, [weak = std::weak_ptr<Impl>(impl_)] {
    if (auto self = weak.lock()) self->now();
  });
}

void Reconnector::stop() { impl_->halt(); }

LinkState Reconnector::state() const { return impl_->state; }
Transport* Reconnector::transport() const { return impl_->state == LinkState::up ? impl_->transport.get() : nullptr; }
std::string Reconnector::description() const { return impl_->opener->description(); }
std::string Reconnector::last_reason() const { return impl_->last_reason; }
std::uint32_t Reconnector::failures() const { return impl_->failures; }

}  // namespace rimu::transport
