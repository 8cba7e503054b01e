#pragma once
// The MTi-1 device session on an open link: the configuration handshake (Handshake) driven
// over a rimu::transport::Transport with Asio. This is what rimud runs on every link-up.
//
// How the daemon uses it (Reconnector's on_up):
// @code
//   session_ = std::make_unique<session::DeviceSession>(io, transport, session_options);
//   session_->start([this](const session::SessionResult& r, std::span<const std::byte> rest) {
//     switch (r.outcome) {
//       case session::Outcome::passive:                     // configure: false
//       case session::Outcome::measuring:                   // configured, streaming again
//         status.device_id = r.device.device_id_hex();       // (empty id when passive)
//         pipeline.feed(rest);                              // bytes after the last reply
//         start_reading();                                  // the session has no read pending
//         break;
//       case session::Outcome::reopen_needed:               // SetBaudrate acked
//         reopen_serial_at(r.reopen_baud);                  // then a new session with
//         break;                                            // line_baud = r.reopen_baud
//       case session::Outcome::failed:                      // r.error->message says what to check
//         reconnector.link_failed(r.error->message);        // (the session closed the link)
//         break;
//       default: break;
//     }
//   });
// @endcode
// If the Reconnector reads the link itself (LinkCallbacks::on_data), use
// `start(handler, DeviceSession::Reads::fed)` and hand every chunk to feed() until the
// handler has run; the handler then runs inside that feed() call (or inside start() for a
// passive session), so the chunks that follow go to the pipeline in order.
#include <boost/asio/io_context.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>

#include "drivers/session/handshake.hpp"
#include "drivers/session/session_options.hpp"
#include "drivers/session/session_result.hpp"
#include "drivers/transport/transport.hpp"

namespace rimu::session {

/**
 * @brief One handshake on one open link (Asio adapter over Handshake).
 *
 * Parses the bytes the device sends (rimu::xbus::FrameParser), feeds the frames and a
 * steady-clock timer to the Handshake, writes what it returns, and reports the end once.
 * Runs on the thread of the io_context; not thread-safe. The Transport must stay open and
 * alive while the session runs (it is not owned).
 */
class DeviceSession {
 public:
  /// The end: the result, and the bytes of the last chunk read after the frame that ended
  /// the session (MTData2 of the new configuration, usually) — valid during the call only.
  using DoneHandler = std::function<void(const SessionResult& result, std::span<const std::byte> rest)>;

  /// Who reads the link while the session runs.
  enum class Reads {
    own,  ///< the session reads the link; the handler runs on the io_context (never inside
          ///< start()); no read of the session is pending when it runs. On failure the
          ///< session closes the link (a pending read cannot be cancelled otherwise).
    fed,  ///< the owner reads and calls feed(); the handler runs inside feed() (or start()
          ///< when passive, or the timer's handler on a timeout); the link is never closed.
  };

  DeviceSession(boost::asio::io_context& io, transport::Transport& link, SessionOptions options);
  /// Cancels a running session (its handler is not called).
  ~DeviceSession();
  DeviceSession(const DeviceSession&) = delete;
  DeviceSession& operator=(const DeviceSession&) = delete;

  /// Starts the handshake; `done` runs exactly once unless cancel() or destruction comes first.
  void start(DoneHandler done, Reads reads = Reads::own);

  /// Reads::fed: the next bytes read from the link. Ignored once the session has ended.
  void feed(std::span<const std::byte> data);
  void feed(std::span<const std::uint8_t> data) { feed(std::as_bytes(data)); }

  /// Stops: no more writes, the timer is cancelled, the handler is never called.
  void cancel();

  /// Started and not yet ended.
  bool running() const;

  /// The state machine (current step, tries, plan) for `status`.
  const Handshake& handshake() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace rimu::session
