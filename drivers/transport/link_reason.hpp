#pragma once
// Sentences for link failures that tell the user what failed and what to check.
#include <boost/system/error_code.hpp>

#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "drivers/transport/transport_kind.hpp"

namespace rimu::transport {

/// "<what>: <OS message> — <hint>", e.g. ("cannot open /dev/ttyUSB0", EACCES, serial) →
/// "cannot open /dev/ttyUSB0: Permission denied — is the user in the dialout group?".
/// Without a hint for the error, just "<what>: <OS message>".
std::string failure_reason(std::string_view what, const boost::system::error_code& code, TransportKind kind);

/// A failed open as an Error: failure_reason's sentence as the message, kind invalid for
/// ENOTTY (`pointer` names the option at fault) and unavailable for every other code.
Error open_error(std::string_view what, const boost::system::error_code& code, TransportKind kind,
                 std::string_view pointer = "");

/// The hint alone for an error on a kind of link ("" when there is none).
std::string failure_hint(const boost::system::error_code& code, TransportKind kind);

/// An error_code from an errno value.
boost::system::error_code errno_code(int err);

}  // namespace rimu::transport
