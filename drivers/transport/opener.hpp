#pragma once
// Knows how to (re)open one configured link; the Reconnector calls it after every loss.
#include "drivers/transport/transport.hpp"
#include "drivers/transport/transport_kind.hpp"

#include <boost/system/error_code.hpp>

#include <functional>
#include <memory>
#include <string>

namespace rimu::transport {

/// Why an open failed: the OS error and a sentence saying what to check, e.g.
/// "cannot open /dev/ttyUSB0: Permission denied — is the user in the dialout group?".
struct OpenFailure {
  boost::system::error_code code;
  std::string reason;
};

/// Completion of an open: a transport on success, else nullptr and the failure.
using OpenHandler = std::function<void(std::unique_ptr<Transport>, const OpenFailure&)>;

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
