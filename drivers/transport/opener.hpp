#pragma once
// Knows how to (re)open one configured link; the Reconnector calls it after every loss.
#include "core/expected.hpp"
#include "drivers/transport/transport.hpp"
#include "drivers/transport/transport_kind.hpp"

#include <functional>
#include <memory>
#include <string>

namespace rimu::transport {

/// An open's outcome: the transport, or the Error whose message says what failed and what
/// to check ("cannot open /dev/ttyUSB0: Permission denied — is the user in the dialout
/// group?", link_reason.hpp). Its kind: unavailable when the link cannot be had now
/// (absent, busy, refused, unreachable, timed out: it may come back), invalid when the
/// options cannot work with what is there (not a tty: pointer "/path"; a rate the adapter
/// does not take: "/baud"). The Reconnector retries either (a device may be replaced).
using OpenResult = Expected<std::unique_ptr<Transport>>;

/// Completion of an open.
using OpenHandler = std::function<void(OpenResult)>;

/// Opens a link afresh each time (by path, address or host name, so a re-enumerated
/// device or a restarted bridge is found again).
class Opener {
 public:
  virtual ~Opener() = default;
  Opener() = default;
  Opener(const Opener&) = delete;
  Opener& operator=(const Opener&) = delete;

  /// Starts an open; `handler` runs on the io_context (never inline), exactly once,
  /// unless the Opener is destroyed first.
  virtual void async_open(OpenHandler handler) = 0;
  /// Abandons a pending open: its handler runs with operation_aborted.
  virtual void cancel() = 0;
  /// The link's description, as the opened Transport will report it.
  virtual std::string description() const = 0;
  /// The kind of link it opens (what a failure's hint is chosen by).
  virtual TransportKind kind() const = 0;
};

}  // namespace rimu::transport
